#pragma once
// The project's version and the versions of the libraries it was built with.
#include <string>

namespace tdgr {

const char* version();  // "0.1.0"
// One line per component: tdgr, MuJoCo (headers and the loaded library), Eigen, FlatBuffers.
std::string version_report(const char* program);

}  // namespace tdgr
