# One doctest executable per CTest label; the default test command runs every label but `slow`.
include(doctest)

add_library(tdgr_doctest_main STATIC doctest_main.cpp)
target_link_libraries(tdgr_doctest_main PUBLIC doctest::doctest)

function(tdgr_test_executable name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tdgr_doctest_main tdgr_trainer tdgr_runtime tdgr_options)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${name} PRIVATE TDGR_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  doctest_discover_tests(${name} TEST_PREFIX "${label}/" PROPERTIES LABELS ${label}
                         ENVIRONMENT "TDGR_MODELS_DIR=${TDGR_MODELS_DIR}")
endfunction()

file(GLOB TDGR_UNIT_TESTS CONFIGURE_DEPENDS runtime/test_*.cpp trainer/test_*.cpp)
tdgr_test_executable(tdgr_unit_tests unit ${TDGR_UNIT_TESTS})

# Memory-bound tests replace the global operator new, so they live in an executable of their own.
file(GLOB TDGR_MEMORY_TESTS CONFIGURE_DEPENDS memory/*.cpp)
tdgr_test_executable(tdgr_memory_tests memory ${TDGR_MEMORY_TESTS})

file(GLOB TDGR_INTEGRATION_TESTS CONFIGURE_DEPENDS integration/*.cpp)
tdgr_test_executable(tdgr_integration_tests integration ${TDGR_INTEGRATION_TESTS})
