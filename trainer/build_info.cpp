#include "trainer/build_info.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "tdgr_git_commit.h"
#include "trainer/atomic_file.hpp"

namespace tdgr {

const char* git_commit() { return TDGR_GIT_COMMIT; }

std::string fnv1a64_hex(const std::string& bytes) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001B3ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

json::Value binary_info() {
  json::Value v;
  v.set("commit", git_commit());
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  v.set("path", ec ? std::string() : exe.string());
  std::string checksum;
  if (!ec) {
    try {
      checksum = fnv1a64_hex(read_file(exe.string()));
    } catch (const std::runtime_error&) {  // unreadable: provenance without a checksum
    }
  }
  v.set("fnv1a64", checksum);
  return v;
}

}  // namespace tdgr
