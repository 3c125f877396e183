# Warning, vector-extension and sanitizer settings, applied to project targets through tdgr_options.
add_library(tdgr_options INTERFACE)
target_compile_options(tdgr_options INTERFACE -Wall -Wextra -Wpedantic)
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
