#include "trainer/checksummed_file.hpp"

#include <cstdint>
#include <cstdio>
#include <mutex>
#include <set>
#include <stdexcept>

#include "tdgr/checksum.hpp"

namespace tdgr {
namespace {
// A run reads its dataset more than once (and a fuzzer a million times): the note once a file a process.
bool first_note_for(const std::string& path) {
  static std::mutex mu;
  static std::set<std::string> noted;
  std::lock_guard<std::mutex> lock(mu);
  return noted.insert(path).second;
}
}  // namespace

std::string checksummed_bytes(const void* data, std::size_t size) {
  // Reserved first: appending the footer to an exact-size copy would reallocate it at twice the size, and
  // a checkpoint (26 MB at the default preset) would briefly take three times its size.
  std::string out;
  out.reserve(size + kChecksumFooterBytes);
  out.assign(static_cast<const char*>(data), size);
  std::uint8_t footer[kChecksumFooterBytes];
  write_checksum_footer(crc32c(data, size), footer);
  out.append(reinterpret_cast<const char*>(footer), sizeof footer);
  return out;
}

std::string_view verified_payload(const std::string& bytes, const std::string& path, const char* what,
                                  const char* identifier) {
  const ChecksumCheck c =
      check_checksum_footer(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  if (c.state == ChecksumCheck::mismatch) {
    char detail[96];
    std::snprintf(detail, sizeof detail, " (stored crc32c %08x, computed %08x)",
                  static_cast<unsigned>(c.stored), static_cast<unsigned>(c.computed));
    throw std::runtime_error(path + ": checksum mismatch: the " + what + " is damaged" + detail);
  }
  if (c.state == ChecksumCheck::absent && bytes.size() >= 8 && bytes.compare(4, 4, identifier, 4) == 0 &&
      first_note_for(path))
    std::fprintf(stderr, "note: %s: no checksum (a %s written before checksums); read unverified\n",
                 path.c_str(), what);
  return std::string_view(bytes.data(), c.payload_size);
}

}  // namespace tdgr
