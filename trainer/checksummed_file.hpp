#pragma once
// The trainer's side of tdgr/checksum.hpp: every file it writes (dataset, checkpoint, policy,
// generator) carries the CRC-32C footer, and every one it reads is checked before it is parsed.
#include <cstddef>
#include <string>
#include <string_view>

namespace tdgr {

// `size` bytes (a finished FlatBuffer) with the checksum footer after them.
std::string checksummed_bytes(const void* data, std::size_t size);

// The payload of a file read whole, without its footer. Throws std::runtime_error
// "PATH: checksum mismatch: the WHAT is damaged (stored crc32c ..., computed ...)". A file without a
// footer is returned whole; when it is one of ours (its FlatBuffers `identifier` at bytes 4..7), written
// before checksums, a note says so on stderr, once a path a process (a foreign file gets only the
// caller's error).
std::string_view verified_payload(const std::string& bytes, const std::string& path, const char* what,
                                  const char* identifier);

}  // namespace tdgr
