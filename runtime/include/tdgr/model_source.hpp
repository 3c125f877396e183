#pragma once
// A verified policy written as C source, for a target without a file system: the model becomes flash
// data (a `const` array the linker places in read-only memory) and every size the program needs becomes
// a #define, so nothing is copied by hand from `tdgr-run inspect`.
//
//   NAME.h  #define NAME_MODEL_BYTES, NAME_MODEL_ALIGNMENT, NAME_ARENA_BYTES, NAME_ARENA_ALIGNMENT,
//           NAME_OBS_DIM, NAME_ACTION_DIM, NAME_NUM_TASKS; NAME_MODEL_DATA (a const void*); the array's
//           extern declaration (C and C++)
//   NAME.c  the array: the file's bytes as little-endian 64-bit words (8-byte aligned, as load_policy
//           asks; about 2.5 characters of source a byte where `xxd -i` writes 6); valid C11 and C++
//
// Host side (stdio): part of tdgr_runtime_files, not of the core. Used by `tdgr-run embed` and
// `tdgr export --c-source`.
#include <cstddef>

#include "tdgr/status.hpp"

namespace tdgr {

// Verifies data[0 .. size) as a policy (load_policy) and plans its inference, then writes
// dir/name.h and dir/name.c (each through a temporary file renamed into place: never half-written).
// `name` must be a C identifier; the macros use it upper-cased. `origin` (a file name, may be empty) is
// recorded in the comments. Refuses a model that does not verify, with the loader's message.
Status write_model_source(const void* data, std::size_t size, const char* name, const char* dir,
                          const char* origin);

// Whether `name` is a C identifier (letters, digits, '_', not starting with a digit, at most 64).
bool is_c_identifier(const char* name);

}  // namespace tdgr
