#include "trainer/build_info.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tdgr_git_commit.h"

namespace tdgr {

const char* git_commit() { return TDGR_GIT_COMMIT; }

json::Value binary_info() {
  json::Value v;
  v.set("commit", git_commit());
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  v.set("path", ec ? std::string() : exe.string());
  std::ifstream f(exe, std::ios::binary);
  std::uint64_t h = 0xCBF29CE484222325ull;
  char buf[1 << 16];
  while (f && !ec) {
    f.read(buf, sizeof buf);
    for (std::streamsize i = 0; i < f.gcount(); ++i) h = (h ^ static_cast<unsigned char>(buf[i])) * 0x100000001B3ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  v.set("fnv1a64", ec ? std::string() : std::string(hex));
  return v;
}

}  // namespace tdgr
