# cmake -DNM=<nm> -DLIBRARY=<archive> -P check_symbols.cmake
# Passes if no object of the archive references a symbol outside the archive other than the C library
# functions listed below, none of which allocates (a C++ library symbol, an allocation or release
# function, an exception, stdio: all refused). Prints what the archive references.
execute_process(COMMAND "${NM}" -P -A "${LIBRARY}" OUTPUT_VARIABLE out RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${LIBRARY}: ${err}")
endif()
# Lines: "archive[object]: symbol type [value size]"
string(REPLACE "\n" ";" lines "${out}")
set(defined "")
set(undefined "")
foreach(line IN LISTS lines)
  if(line MATCHES "^[^ ]+: ([^ ]+) ([A-Za-z])( |$)")
    set(sym "${CMAKE_MATCH_1}")
    if(CMAKE_MATCH_2 STREQUAL "U")
      list(APPEND undefined "${sym}")
    elseif(NOT CMAKE_MATCH_2 MATCHES "^[wv]$")
      list(APPEND defined "${sym}")
    endif()
  endif()
endforeach()
list(REMOVE_DUPLICATES undefined)
if(defined)
  list(REMOVE_ITEM undefined ${defined})
endif()
list(SORT undefined)

# Never: what allocates or releases memory, or throws (an exception object comes from the heap).
set(heap_regex "^(malloc|calloc|realloc|reallocarray|free|aligned_alloc|posix_memalign|memalign|valloc|pvalloc|strdup|strndup|__libc_malloc|__cxa_allocate_exception|__cxa_throw.*|_Zn[wa][jm].*|_Zd[la]Pv.*|_ZSt[0-9]+__throw_.*)$")
# Allowed: C library functions that take no memory of their own, the ELF and Arm EABI helpers, the
# stack protector, the unwinder's personality routine (cleanups the sanitizers add; it allocates
# nothing), and the sanitizers' run-time (asan preset; its fake stacks are not the heap).
set(allowed_regex "^(memcpy|memmove|memset|memcmp|memchr|strlen|strnlen|strcmp|strncmp|strchr|strstr|__memcpy_chk|__memset_chk|__stack_chk_fail|__stack_chk_guard|_GLOBAL_OFFSET_TABLE_|__gxx_personality_v0|_Unwind_Resume|__aeabi_.*|__gnu_.*|__asan_.*|__ubsan_.*|__sanitizer_.*|tanhf|expf|fabsf|log10|pow|floor|nearbyint)$")

set(heap "")
set(other "")
foreach(sym IN LISTS undefined)
  if(sym MATCHES "${heap_regex}")
    list(APPEND heap "${sym}")
  elseif(NOT sym MATCHES "${allowed_regex}")
    list(APPEND other "${sym}")
  endif()
endforeach()
get_filename_component(name "${LIBRARY}" NAME)
list(JOIN undefined " " all)
message(STATUS "${name} references: ${all}")
if(heap)
  list(JOIN heap " " h)
  message(FATAL_ERROR "${name} references the heap: ${h}")
endif()
if(other)
  list(JOIN other " " o)
  message(FATAL_ERROR "${name} references symbols outside the allowed C library functions: ${o} "
                      "(if one of them takes no memory, add it to tests/heapfree/check_symbols.cmake)")
endif()
message(STATUS "${name}: no heap allocation, release or exception referenced")
