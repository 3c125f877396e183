# Benchmarks print tables; they are built with the project but never run by the test suite.
add_executable(tdgr_bench_env bench_env.cpp)
target_link_libraries(tdgr_bench_env PRIVATE tdgr_runtime CLI11::CLI11 tdgr_options)
target_include_directories(tdgr_bench_env PRIVATE "${PROJECT_SOURCE_DIR}")

add_executable(tdgr_bench_learner bench_learner.cpp)
target_link_libraries(tdgr_bench_learner PRIVATE tdgr_trainer CLI11::CLI11 tdgr_options)

add_executable(tdgr_bench_unet bench_unet.cpp)
target_link_libraries(tdgr_bench_unet PRIVATE tdgr_trainer CLI11::CLI11 tdgr_options)

add_executable(tdgr_bench_replay bench_replay.cpp)
target_link_libraries(tdgr_bench_replay PRIVATE tdgr_trainer CLI11::CLI11 tdgr_options)

add_executable(tdgr_bench_policy bench_policy.cpp)
target_link_libraries(tdgr_bench_policy PRIVATE tdgr_trainer CLI11::CLI11 tdgr_options)

add_executable(tdgr_bench_damage bench_damage.cpp)
target_link_libraries(tdgr_bench_damage PRIVATE tdgr_trainer CLI11::CLI11 tdgr_options)
