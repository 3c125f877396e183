#include "runtime/model_file.hpp"

#include <sys/stat.h>

#include <cerrno>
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
  *size = static_cast<std::size_t>(st.st_size);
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
