# The trainer: data collection, (later) learners, generators, methods and the protocol, and the tdgr CLI.
add_library(tdgr_trainer STATIC
  atomic_file.cpp)
target_include_directories(tdgr_trainer PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(tdgr_trainer PUBLIC tdgr_runtime tdgr_schema PRIVATE tdgr_options)
