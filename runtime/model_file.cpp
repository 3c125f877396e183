#include "tdgr/model_file.hpp"

#include "tdgr/checksum.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace tdgr {

Status file_size(const char* path, std::size_t* size) {
  *size = 0;
  struct stat st;
  if (::stat(path, &st) != 0)
    return Status::error(StatusCode::not_found, "%s: cannot open (%s)", path, std::strerror(errno));
  if (S_ISDIR(st.st_mode))
    return Status::error(StatusCode::io_error, "%s: is a directory, not a model file", path);
  if (!S_ISREG(st.st_mode)) return Status::error(StatusCode::io_error, "%s: not a regular file", path);
  if (st.st_size == 0)
    return Status::error(StatusCode::invalid_model, "%s: empty file, not a tdgr model", path);
  if (static_cast<unsigned long long>(st.st_size) > static_cast<unsigned long long>(SIZE_MAX / 2))
    return Status::error(StatusCode::invalid_model,
                         "%s: %lld bytes, too large for this machine's address space", path,
                         static_cast<long long>(st.st_size));
  *size = static_cast<std::size_t>(st.st_size);
  return Status::success();
}

Status check_model_header(const char* path, std::size_t size, const char* const* identifiers, int count,
                          const char* what) {
  unsigned char head[12] = {0};
  std::FILE* f = std::fopen(path, "rb");
  if (!f) return Status::error(StatusCode::io_error, "%s: cannot open (%s)", path, std::strerror(errno));
  const std::size_t got = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  bool known = false;
  for (int i = 0; i < count && got == sizeof head; ++i)
    known = known || std::memcmp(head + 8, identifiers[i], 4) == 0;
  if (!known) {
    char expected[64] = "";
    for (int i = 0; i < count; ++i)
      std::snprintf(expected + std::strlen(expected), sizeof expected - std::strlen(expected), "%s'%.4s'",
                    i == 0 ? "" : " or ", identifiers[i]);
    return Status::error(StatusCode::invalid_model, "%s: not a tdgr %s (expected file identifier %s)", path,
                         what, expected);
  }
  const std::uint64_t prefix =
      static_cast<std::uint64_t>(head[0]) | static_cast<std::uint64_t>(head[1]) << 8 |
      static_cast<std::uint64_t>(head[2]) << 16 | static_cast<std::uint64_t>(head[3]) << 24;
  if (prefix + 4 != size && prefix + 4 + kChecksumFooterBytes != size)  // with or without a checksum
    return Status::error(StatusCode::invalid_model, "%s: %s: the file holds %zu bytes, its header says %llu",
                         path, size < prefix + 4 ? "truncated" : "trailing data", size,
                         static_cast<unsigned long long>(prefix + 4));
  return Status::success();
}

Status read_file_into(const char* path, void* buffer, std::size_t capacity, std::size_t* size) {
  Status s = file_size(path, size);
  if (!s) return s;
  if (*size > capacity)
    return Status::error(StatusCode::invalid_argument, "%s: %zu bytes do not fit the %zu-byte buffer", path,
                         *size, capacity);
  std::FILE* f = std::fopen(path, "rb");
  if (!f) return Status::error(StatusCode::io_error, "%s: cannot open (%s)", path, std::strerror(errno));
  const std::size_t got = std::fread(buffer, 1, *size, f);
  std::fclose(f);
  if (got != *size) return Status::error(StatusCode::io_error, "%s: read %zu of %zu bytes", path, got, *size);
  return Status::success();
}

}  // namespace tdgr
