# The trainer: data collection, (later) learners, generators, methods and the protocol, and the tdgr CLI.
# A method is its file under methods/ and its name in TDGR_METHODS (methods/method_registry.cpp).
file(GLOB TDGR_METHOD_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/methods/*.cpp")
add_library(tdgr_trainer STATIC
  ${TDGR_METHOD_SOURCES}
  atomic_file.cpp
  checksummed_file.cpp
  run_lock.cpp
  json.cpp
  dataset.cpp
  collect.cpp
  expert_phases.cpp
  learner.cpp
  evaluate.cpp
  stream.cpp
  samples.cpp
  train_loop.cpp
  run_config.cpp
  config_fields.cpp
  metrics.cpp
  run_metrics.cpp
  regularizers/ewc_penalty.cpp
  regularizers/packnet_masks.cpp
  statistics.cpp
  paper_results.cpp
  gan/wgan_gp.cpp
  checkpoint.cpp
  progress.cpp
  run.cpp
  run_eta.cpp
  run_folder.cpp
  sweep.cpp
  sweep_runner.cpp
  parallel.cpp
  thread_team.cpp
  build_info.cpp
  figures.cpp
  svg.cpp
  choices.cpp
  replay/windows.cpp
  replay/replay_budget.cpp
  replay/replay_plan.cpp
  replay/window_generator.cpp
  replay/spread_anchor.cpp
  replay/task_standardizer.cpp
  replay/oracle_replay.cpp
  replay/replay_fidelity.cpp
  cli/train_command.cpp
  cli/sweep_command.cpp
  cli/report_command.cpp
  cli/collect_command.cpp
  diffusion/gaussian_diffusion.cpp
  diffusion/mlp_denoiser.cpp
  toy.cpp
  cli/toy_command.cpp
  cli/ablate_command.cpp
  diffusion/temporal_unet.cpp
  export.cpp
  quantize.cpp
  cli/export_command.cpp
  cli/fidelity_command.cpp)
target_include_directories(tdgr_trainer PUBLIC "${PROJECT_SOURCE_DIR}")
# The source commit, refreshed at every build (cmake/git_commit.cmake), for the runs' provenance.
set(TDGR_GIT_COMMIT_HEADER "${CMAKE_CURRENT_BINARY_DIR}/generated/tdgr_git_commit.h")
add_custom_target(tdgr_git_commit
  COMMAND "${CMAKE_COMMAND}" -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${TDGR_GIT_COMMIT_HEADER}
          -P "${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake"
  BYPRODUCTS "${TDGR_GIT_COMMIT_HEADER}"
  COMMENT "source commit" VERBATIM)
add_dependencies(tdgr_trainer tdgr_git_commit)
target_include_directories(tdgr_trainer PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)  # json.cpp's text; nothing else sees it
target_link_libraries(tdgr_trainer PUBLIC tdgr_runtime tdgr_schema Eigen3::Eigen Threads::Threads PRIVATE tdgr_options
                      nlohmann_json::nlohmann_json)

add_executable(tdgr cli/tdgr.cpp)
target_link_libraries(tdgr PRIVATE tdgr_trainer CLI11::CLI11 tdgr_options)
