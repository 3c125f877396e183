# Warning, vector-extension and sanitizer settings, applied to project targets through tdgr_options.
add_library(tdgr_options INTERFACE)
target_compile_options(tdgr_options INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 warns inside its own AVX-512 intrinsics when Eigen inlines them ("'__Y' may be used
# uninitialized", GCC bug 105593, fixed in GCC 13): a false positive that no project code can avoid.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(tdgr_options INTERFACE -Wno-maybe-uninitialized)
endif()
if(TDGR_WERROR)
  target_compile_options(tdgr_options INTERFACE -Werror)
endif()
if(TDGR_NATIVE AND NOT CMAKE_CROSSCOMPILING)
  target_compile_options(tdgr_options INTERFACE -march=native)
endif()
if(TDGR_SANITIZE)
  target_compile_options(tdgr_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                -fno-sanitize-recover=undefined)
  target_link_options(tdgr_options INTERFACE -fsanitize=address,undefined)
endif()
