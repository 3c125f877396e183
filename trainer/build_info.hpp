#pragma once
// Which binary made a run: the source commit it was built from (with "-dirty" for uncommitted
// changes) and the executable's own path and checksum, so a reported number can be traced to the
// exact binary and rebuilt.
#include <string>

#include "trainer/json.hpp"

namespace tdgr {

const char* git_commit();
// {"commit": ..., "path": /proc/self/exe, "fnv1a64": checksum of that file}
json::Value binary_info();

}  // namespace tdgr
