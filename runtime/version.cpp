#include "tdgr/version.hpp"

#include <flatbuffers/base.h>
#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include <cstdio>

#ifndef TDGR_VERSION
#error "TDGR_VERSION must be defined by the build"
#endif

namespace tdgr {

const char* version() { return TDGR_VERSION; }

std::string version_report(const char* program) {
  char buf[512];
  const int header = mjVERSION_HEADER;
  std::snprintf(buf, sizeof buf,
                "%s %s\n"
                "  MuJoCo      %d.%d.%d (headers), %s (library)\n"
                "  Eigen       %d.%d.%d\n"
                "  FlatBuffers %d.%d.%d\n",
                program, TDGR_VERSION, header / 100, (header / 10) % 10, header % 10, mj_versionString(),
                EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, FLATBUFFERS_VERSION_MAJOR,
                FLATBUFFERS_VERSION_MINOR, FLATBUFFERS_VERSION_REVISION);
  return buf;
}

}  // namespace tdgr
