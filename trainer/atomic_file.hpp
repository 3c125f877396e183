#pragma once
// Writing a file so that readers see either the old file or the whole new one, never a part: write to
// a temporary name in the same directory, flush, then rename over the target.
#include <string>
#include <string_view>

namespace tdgr {

// Throws std::runtime_error naming the path on failure; the temporary file is removed. The directory is
// synced after the rename.
void write_file_atomic(const std::string& path, std::string_view bytes);
// Whether a file name is one of write_file_atomic's temporaries ("NAME.tmp.PID"), left behind by a
// writer that was killed mid-write.
bool is_temporary_file_name(const std::string& name);

// Reads a whole file; throws std::runtime_error naming the path if it cannot be read.
std::string read_file(const std::string& path);

}  // namespace tdgr
