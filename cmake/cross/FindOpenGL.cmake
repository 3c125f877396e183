# A stand-in for CMake's FindOpenGL, used only in cross builds whose target has MuJoCo but not OpenGL's
# development files (cmake/Dependencies.cmake). MuJoCo's CMake config asks for OpenGL, but its
# mujoco::mujoco target links no OpenGL library (the runtime renders nothing), so the question is
# answered without creating any OpenGL target: a program that really used OpenGL would fail to link.
set(OpenGL_FOUND TRUE)
set(OPENGL_FOUND TRUE)
if(NOT TDGR_OPENGL_STAND_IN_TOLD)
  set(TDGR_OPENGL_STAND_IN_TOLD TRUE)
  message(STATUS "tdgr: no OpenGL for ${CMAKE_SYSTEM_PROCESSOR}; MuJoCo's config is told it exists "
                 "(mujoco::mujoco does not link it)")
endif()
