#pragma once
// Integrity of every file the project writes (dataset, checkpoint, policy, generator): CRC-32C
// (Castagnoli) of the whole payload, in an 8-byte footer after it. Table-driven (slice-by-8, tables built
// at compile time), heap-free and the same on every target, so the runtime core checks a model in flash
// as it checks one read from a file. A FlatBuffers verifier checks structure, not values: one flipped
// bit in a bias (2.3e37) verified and the policy then scored 0 % (issue 22, case 2).
//
// Footer: [CRC-32C of the payload, uint32 little-endian]["TDCK"]. Files written before checksums have
// no footer and still load, reported as unverified.
#include <cstddef>
#include <cstdint>

#include "tdgr/status.hpp"

namespace tdgr {

constexpr std::size_t kChecksumFooterBytes = 8;
constexpr char kChecksumMagic[4] = {'T', 'D', 'C', 'K'};

// CRC-32C of `size` bytes, continuing from `crc` (0 to start).
std::uint32_t crc32c(const void* data, std::size_t size, std::uint32_t crc = 0);

// The footer for a payload whose CRC-32C is `crc`.
void write_checksum_footer(std::uint32_t crc, std::uint8_t out[kChecksumFooterBytes]);

struct ChecksumCheck {
  enum State { absent, verified, mismatch } state = absent;
  std::size_t payload_size = 0;  // the bytes before the footer (all of them when there is none)
  std::uint32_t stored = 0, computed = 0;
};
// Whether `bytes` ends in a footer (its magic), and if so whether the CRC of what precedes it matches.
ChecksumCheck check_checksum_footer(const std::uint8_t* bytes, std::size_t size);

// A size-prefixed model file (policy, generator) of `size` bytes: its uint32 prefix (read by the caller
// after checking size >= 4) against the size, with or without a footer, then the checksum. *check gets
// the footer's state; the FlatBuffer is the first check->payload_size bytes. `what` names the kind. The
// prefix says where the payload ends, so a footer is expected exactly when the file is 8 bytes longer.
Status check_model_bytes(const std::uint8_t* bytes, std::size_t size, const char* what, ChecksumCheck* check);
// The checksum's line for `inspect`: "crc32c 1a2b3c4d (verified)" or "none (...)".
void describe_checksum(const ChecksumCheck& check, char* out, std::size_t capacity);

}  // namespace tdgr
