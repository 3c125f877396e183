#include "tdgr/checksum.hpp"
#include "tdgr/text_format.hpp"

#include <array>
#include <cstring>

namespace tdgr {
namespace {

constexpr std::uint32_t kPolynomial = 0x82F63B78u;  // CRC-32C, reflected

// tables[k][b]: the CRC of byte b followed by k zero bytes, for eight bytes a step (slice-by-8).
constexpr std::array<std::array<std::uint32_t, 256>, 8> make_tables() {
  std::array<std::array<std::uint32_t, 256>, 8> t{};
  for (std::uint32_t b = 0; b < 256; ++b) {
    std::uint32_t c = b;
    for (int i = 0; i < 8; ++i) c = (c & 1u) ? (c >> 1) ^ kPolynomial : c >> 1;
    t[0][b] = c;
  }
  for (std::uint32_t b = 0; b < 256; ++b)
    for (int k = 1; k < 8; ++k) t[k][b] = (t[k - 1][b] >> 8) ^ t[0][t[k - 1][b] & 0xffu];
  return t;
}
constexpr auto kTables = make_tables();

std::uint32_t load_le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

}  // namespace

std::uint32_t crc32c(const void* data, std::size_t size, std::uint32_t crc) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::uint32_t c = ~crc;
  // Bytes are read one at a time into words, so the result does not depend on alignment or byte order.
  while (size >= 8) {
    const std::uint32_t lo = load_le32(p) ^ c;
    const std::uint32_t hi = load_le32(p + 4);
    c = kTables[7][lo & 0xffu] ^ kTables[6][(lo >> 8) & 0xffu] ^ kTables[5][(lo >> 16) & 0xffu] ^
        kTables[4][lo >> 24] ^ kTables[3][hi & 0xffu] ^ kTables[2][(hi >> 8) & 0xffu] ^
        kTables[1][(hi >> 16) & 0xffu] ^ kTables[0][hi >> 24];
    p += 8;
    size -= 8;
  }
  while (size-- > 0) c = (c >> 8) ^ kTables[0][(c ^ *p++) & 0xffu];
  return ~c;
}

void write_checksum_footer(std::uint32_t crc, std::uint8_t out[kChecksumFooterBytes]) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(crc >> (8 * i));
  std::memcpy(out + 4, kChecksumMagic, 4);
}

namespace {
ChecksumCheck verify_footer(const std::uint8_t* bytes, std::size_t payload_size) {
  ChecksumCheck r;
  r.payload_size = payload_size;
  r.stored = load_le32(bytes + payload_size);
  r.computed = crc32c(bytes, payload_size);
  r.state = r.stored == r.computed ? ChecksumCheck::verified : ChecksumCheck::mismatch;
  return r;
}
}  // namespace

ChecksumCheck check_checksum_footer(const std::uint8_t* bytes, std::size_t size) {
  if (size < kChecksumFooterBytes || std::memcmp(bytes + size - 4, kChecksumMagic, 4) != 0) {
    ChecksumCheck r;
    r.payload_size = size;
    return r;
  }
  return verify_footer(bytes, size - kChecksumFooterBytes);
}

Status check_model_bytes(const std::uint8_t* bytes, std::size_t size, const char* what,
                         ChecksumCheck* check) {
  *check = ChecksumCheck{};
  const std::uint64_t payload = 4ull + load_le32(bytes);
  if (size != payload && size != payload + kChecksumFooterBytes)
    return Status::error(StatusCode::invalid_model, "%s: the file holds %zu bytes, its header says %llu%s",
                         size < payload + kChecksumFooterBytes ? "truncated" : "trailing data", size,
                         static_cast<unsigned long long>(payload),
                         size > payload ? " and a checksum footer of 8" : "");
  check->payload_size = size;
  if (size == payload) return Status::success();  // written before checksums
  if (std::memcmp(bytes + size - 4, kChecksumMagic, 4) != 0)
    return Status::error(StatusCode::invalid_model,
                         "trailing data: 8 bytes after the %s, not a checksum footer", what);
  *check = verify_footer(bytes, static_cast<std::size_t>(payload));
  if (check->state == ChecksumCheck::mismatch)
    return Status::error(StatusCode::invalid_model,
                         "checksum mismatch: the %s is damaged (stored crc32c %08x, computed %08x)", what,
                         static_cast<unsigned>(check->stored), static_cast<unsigned>(check->computed));
  return Status::success();
}

void describe_checksum(const ChecksumCheck& check, char* out, std::size_t capacity) {
  if (check.state == ChecksumCheck::verified)
    format_text(out, capacity, "crc32c %08x (verified)", static_cast<unsigned>(check.computed));
  else if (check.state == ChecksumCheck::mismatch)
    format_text(out, capacity, "crc32c %08x, computed %08x (MISMATCH)", static_cast<unsigned>(check.stored),
                static_cast<unsigned>(check.computed));
  else
    format_text(out, capacity, "none (written before checksums; loaded unverified)");
}

}  // namespace tdgr
