# The runtime core's tests (label core): built in every configuration, the cross builds included, where
# CTest runs them through the toolchain's CMAKE_CROSSCOMPILING_EMULATOR (qemu). They read the fixture
# (core_cases.hpp) from the source tree, which qemu's user mode sees as it is.
set(TDGR_CORE_FIXTURES "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
add_executable(tdgr_core_tests test_core_checksum.cpp test_core_mlp.cpp test_core_policy.cpp
                               test_core_text_format.cpp test_core_model_source.cpp)
target_link_libraries(tdgr_core_tests PRIVATE tdgr_doctest_main tdgr_runtime_core tdgr_runtime_files Eigen3::Eigen
                                              tdgr_schema tdgr_options)
target_include_directories(tdgr_core_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests")
set(TDGR_CORE_TMP "${CMAKE_CURRENT_BINARY_DIR}/tmp")
file(MAKE_DIRECTORY "${TDGR_CORE_TMP}")
target_compile_definitions(tdgr_core_tests PRIVATE TDGR_CORE_FIXTURES="${TDGR_CORE_FIXTURES}"
                                                   TDGR_CORE_TMP="${TDGR_CORE_TMP}")
if(TDGR_PORTABLE_MLP)
  target_compile_definitions(tdgr_core_tests PRIVATE TDGR_PORTABLE_MLP)
  target_compile_options(tdgr_core_tests PRIVATE -ffp-contract=off)  # its reference kernel, as the core's
endif()
doctest_discover_tests(tdgr_core_tests TEST_PREFIX "core/" PROPERTIES LABELS core)

# Writes the fixture on the host from the trainer's learner and exporter (not run by the tests):
#   build/ci/tests/core/tdgr_make_core_fixture tests/core/fixtures
if(TARGET tdgr_trainer)
  add_executable(tdgr_make_core_fixture make_core_fixture.cpp)
  target_link_libraries(tdgr_make_core_fixture PRIVATE tdgr_trainer tdgr_runtime_core tdgr_options)
  target_include_directories(tdgr_make_core_fixture PRIVATE "${PROJECT_SOURCE_DIR}/tests")
endif()
