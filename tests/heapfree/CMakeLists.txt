# The heap-free check of the runtime core (label heapfree), two ways:
#  - at link level: no object of libtdgr_runtime_core.a references an allocation or release function,
#    nor anything outside a short list of C library functions known not to allocate (check_symbols.cmake);
#  - at run time: the core's tests in a program where malloc, free, operator new and delete (every variant)
#    trap (heapfree_trap.cpp, heapfree_main.cpp).
# Each has a negative control: the same core built with TDGR_HEAPFREE_SELFTEST_ALLOC (one `new` a policy
# step, runtime/policy_inference.cpp) must fail both, and the trap must fire on a direct operator new.
set(TDGR_FIXTURE_DIR "${PROJECT_SOURCE_DIR}/tests/core/fixtures")
set(TDGR_HEAPFREE_EMULATOR ${CMAKE_CROSSCOMPILING_EMULATOR})

# The core again, with the deliberate allocation.
add_library(tdgr_runtime_core_selftest_alloc STATIC ${TDGR_CORE_SOURCES})
tdgr_runtime_core_settings(tdgr_runtime_core_selftest_alloc)
target_compile_definitions(tdgr_runtime_core_selftest_alloc PRIVATE TDGR_HEAPFREE_SELFTEST_ALLOC)

set(TDGR_CHECK_SYMBOLS "${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake")
add_test(NAME heapfree/core-symbols
         COMMAND "${CMAKE_COMMAND}" "-DNM=${CMAKE_NM}" "-DLIBRARY=$<TARGET_FILE:tdgr_runtime_core>"
                 -P "${TDGR_CHECK_SYMBOLS}")
set_tests_properties(heapfree/core-symbols PROPERTIES LABELS heapfree)
add_test(NAME heapfree/core-symbols-deliberate-allocation
         COMMAND "${CMAKE_COMMAND}" "-DNM=${CMAKE_NM}" "-DLIBRARY=$<TARGET_FILE:tdgr_runtime_core_selftest_alloc>"
                 -P "${TDGR_CHECK_SYMBOLS}")
set_tests_properties(heapfree/core-symbols-deliberate-allocation PROPERTIES LABELS heapfree
                     PASS_REGULAR_EXPRESSION "references the heap: .*_Zna")

# The sanitizers bring their own allocator, which this program would replace: the run-time check is
# left to the other configurations (the symbol check still runs).
if(TDGR_SANITIZE)
  return()
endif()

function(tdgr_heapfree_executable name core)
  add_executable(${name} heapfree_main.cpp heapfree_trap.cpp heapfree_fixture.cpp)
  target_link_libraries(${name} PRIVATE ${core} tdgr_options)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_compile_definitions(${name} PRIVATE TDGR_FIXTURE_POLICY="${TDGR_FIXTURE_DIR}/policy.tdgrp"
                                             TDGR_FIXTURE_CASES="${TDGR_FIXTURE_DIR}/cases.bin")
endfunction()
set_source_files_properties(heapfree_fixture.cpp PROPERTIES
                            OBJECT_DEPENDS "${TDGR_FIXTURE_DIR}/policy.tdgrp;${TDGR_FIXTURE_DIR}/cases.bin")
tdgr_heapfree_executable(tdgr_heapfree_tests tdgr_runtime_core)
tdgr_heapfree_executable(tdgr_heapfree_tests_selftest_alloc tdgr_runtime_core_selftest_alloc)

set(TDGR_EXPECT_TRAP "${CMAKE_CURRENT_SOURCE_DIR}/expect_trap.sh")
add_test(NAME heapfree/core COMMAND tdgr_heapfree_tests)
add_test(NAME heapfree/positive-control
         COMMAND bash "${TDGR_EXPECT_TRAP}" "TRAP: operator new called" ${TDGR_HEAPFREE_EMULATOR}
                 $<TARGET_FILE:tdgr_heapfree_tests> --positive-control)
add_test(NAME heapfree/deliberate-allocation-traps
         COMMAND bash "${TDGR_EXPECT_TRAP}" "TRAP: operator new\\[\\] called" ${TDGR_HEAPFREE_EMULATOR}
                 $<TARGET_FILE:tdgr_heapfree_tests_selftest_alloc>)
set_tests_properties(heapfree/core heapfree/positive-control heapfree/deliberate-allocation-traps
                     PROPERTIES LABELS heapfree)
