#pragma once
// Which binary made a run: the source commit it was built from (with "-dirty" for uncommitted
// changes) and the executable's own path and checksum, so a reported number can be traced to the
// exact binary and rebuilt.
#include <string>

#include "trainer/json.hpp"

namespace tdgr {

const char* git_commit();
// FNV-1a 64 of bytes, as 16 hex digits (dataset and binary checksums).
std::string fnv1a64_hex(const std::string& bytes);
// {"commit": ..., "path": /proc/self/exe, "fnv1a64": checksum of that file}
json::Value binary_info();

}  // namespace tdgr
