# `cmake --install BUILD --prefix PREFIX`: the runtime as a package other projects consume.
#   PREFIX/include/tdgr/*.hpp                  the public headers (#include <tdgr/policy_inference.hpp>)
#   PREFIX/lib/libtdgr_runtime_core.a, ...     the libraries (static)
#   PREFIX/lib/cmake/tdgr/                     find_package(tdgr): tdgr::runtime_core, tdgr::runtime_files,
#                                              tdgr::runtime (with MuJoCo), tdgr::tdgr-run
#   PREFIX/lib/pkgconfig/tdgr-runtime-core.pc  and tdgr-runtime.pc, for builds without CMake
#   PREFIX/share/tdgr/models/                  the MJCF scenes tdgr::runtime loads
#   PREFIX/bin/tdgr-run, tdgr-policy-eval      (TDGR_BUILD_TOOLS)
# The installed libraries carry none of the project's build flags, and name no Eigen, FlatBuffers or
# generated schema (all private to the core's sources).
include(CMakePackageConfigHelpers)

set(TDGR_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/tdgr")
install(TARGETS ${TDGR_INSTALL_TARGETS} EXPORT tdgrTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
# The headers of what was built: the MuJoCo side's only with tdgr::runtime, the files' only off bare metal.
set(TDGR_HEADERS_NOT_BUILT "")
if(TDGR_CORE_ONLY)
  list(APPEND TDGR_HEADERS_NOT_BUILT control_loop expert policy_loop process_memory scene task task_registry
       version)
endif()
if(NOT TARGET tdgr_runtime_files)
  list(APPEND TDGR_HEADERS_NOT_BUILT model_file model_source)
endif()
set(TDGR_HEADER_EXCLUDES "")
foreach(h IN LISTS TDGR_HEADERS_NOT_BUILT)
  list(APPEND TDGR_HEADER_EXCLUDES PATTERN "${h}.hpp" EXCLUDE)
endforeach()
install(DIRECTORY "${PROJECT_SOURCE_DIR}/runtime/include/tdgr" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        ${TDGR_HEADER_EXCLUDES})
if(NOT TDGR_CORE_ONLY)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/models/" DESTINATION "${CMAKE_INSTALL_DATADIR}/tdgr/models")
endif()

install(EXPORT tdgrTargets NAMESPACE tdgr:: DESTINATION "${TDGR_CMAKE_DIR}")
set(TDGR_PACKAGE_HAS_RUNTIME OFF)
if(NOT TDGR_CORE_ONLY)
  set(TDGR_PACKAGE_HAS_RUNTIME ON)
endif()
configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/tdgrConfig.cmake.in"
                              "${CMAKE_CURRENT_BINARY_DIR}/tdgrConfig.cmake" INSTALL_DESTINATION "${TDGR_CMAKE_DIR}")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/tdgrConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/tdgrConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/tdgrConfigVersion.cmake"
        DESTINATION "${TDGR_CMAKE_DIR}")

# pkg-config: paths relative to the .pc file's place, so a moved install still works.
file(RELATIVE_PATH TDGR_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
set(TDGR_PC_CORE_LIBS "-ltdgr_runtime_files -ltdgr_runtime_core -lm")
if(NOT TARGET tdgr_runtime_files)  # bare metal
  set(TDGR_PC_CORE_LIBS "-ltdgr_runtime_core -lm")
endif()
foreach(pc IN ITEMS tdgr-runtime-core tdgr-runtime)
  if(pc STREQUAL "tdgr-runtime" AND TDGR_CORE_ONLY)
    continue()
  endif()
  configure_file("${CMAKE_CURRENT_LIST_DIR}/${pc}.pc.in" "${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc" @ONLY)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
endforeach()
