#pragma once
// Model files read into caller-owned memory, for hosts with a file system. Not part of the runtime core
// (tdgr/policy_inference.hpp): the core takes a byte buffer, wherever it came from (a file read with
// these, a mapped file, flash, or an array linked into the program).
#include <cstddef>

#include "tdgr/status.hpp"

namespace tdgr {

// Reads a whole file into a caller-owned buffer of `capacity` bytes. *size gets the file's size (also
// when it does not fit, with an error), so a caller can ask for the size first with capacity 0.
Status read_file_into(const char* path, void* buffer, std::size_t capacity, std::size_t* size);
// The size of a regular file, with a clear error for a missing file, a directory or an empty file.
Status file_size(const char* path, std::size_t* size);
// Reads only the first 12 bytes of a size-prefixed model file and checks them against its size on disk
// and the expected identifiers (e.g. "TDGP", "TDGG"), so that a foreign or huge file is refused before a
// buffer for it is reserved (a 3 GiB file took 3 GiB and 270 s to be told "not a tdgr policy").
// `what` names the kind in the message ("policy": "not a tdgr policy (expected file identifier 'TDGP')").
Status check_model_header(const char* path, std::size_t size, const char* const* identifiers, int count,
                          const char* what);

}  // namespace tdgr
