// The files' CRC-32C (tdgr/checksum.hpp) on every target the core builds for (the cross builds run
// this under qemu): the standard check value, the same result at every length and alignment as a
// bit-at-a-time reference, and a policy whose one flipped bit a FlatBuffers verifier cannot see
// (a bias turned into ~1e37, issue 22 case 2) refused once the file carries its checksum.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "tdgr/checksum.hpp"
#include "tdgr/model_file.hpp"
#include "tdgr/policy_model.hpp"

using namespace tdgr;

namespace {

// CRC-32C one bit at a time, straight from the polynomial.
std::uint32_t bitwise_crc32c(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int b = 0; b < 8; ++b) c = (c & 1u) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
  }
  return ~c;
}

struct Buffer {
  std::vector<std::uint64_t> words;  // 8-byte aligned, as the loaders require
  std::size_t size = 0;
  std::uint8_t* data() { return reinterpret_cast<std::uint8_t*>(words.data()); }
};

Buffer fixture_policy() {
  const std::string path = std::string(TDGR_CORE_FIXTURES) + "/policy.tdgrp";
  Buffer f;
  REQUIRE(file_size(path.c_str(), &f.size).ok());
  f.words.resize(f.size / 8 + 2);  // room for a footer
  REQUIRE(read_file_into(path.c_str(), f.words.data(), f.words.size() * 8, &f.size).ok());
  return f;
}

void add_footer(Buffer& f) {
  write_checksum_footer(crc32c(f.data(), f.size), f.data() + f.size);
  f.size += kChecksumFooterBytes;
}

}  // namespace

TEST_CASE(
    "checksum: CRC-32C's check value, and slice-by-8 equal to the bitwise CRC at every length and offset") {
  const char* check = "123456789";
  CHECK(crc32c(check, 9) == 0xE3069283u);
  CHECK(crc32c(check, 0) == 0u);
  CHECK(crc32c(check + 4, 5, crc32c(check, 4)) == 0xE3069283u);  // continued in pieces
  std::vector<std::uint8_t> bytes(300);
  std::uint32_t x = 12345;
  for (auto& b : bytes) b = static_cast<std::uint8_t>((x = x * 1103515245u + 12345u) >> 24);
  for (std::size_t offset = 0; offset < 8; ++offset)
    for (std::size_t n = 0; n + offset <= 80; ++n)
      REQUIRE_MESSAGE(crc32c(bytes.data() + offset, n) == bitwise_crc32c(bytes.data() + offset, n), offset,
                      " ", n);
  CHECK(crc32c(bytes.data(), bytes.size()) == bitwise_crc32c(bytes.data(), bytes.size()));
}

TEST_CASE("checksum: a policy written before checksums loads unverified, one with its footer verified") {
  Buffer f = fixture_policy();
  PolicyModel m;
  REQUIRE(load_policy(f.data(), f.size, &m).ok());
  CHECK(m.checksum.state == ChecksumCheck::absent);
  char line[96];
  describe_checksum(m.checksum, line, sizeof line);
  CHECK(std::string(line).find("none") == 0);

  const std::size_t payload = f.size;
  add_footer(f);
  const Status s = load_policy(f.data(), f.size, &m);
  INFO(s.what());
  REQUIRE(s.ok());
  CHECK(m.checksum.state == ChecksumCheck::verified);
  CHECK(m.checksum.payload_size == payload);
  CHECK(m.file_bytes == f.size);
  describe_checksum(m.checksum, line, sizeof line);
  CHECK(std::string(line).find("(verified)") != std::string::npos);
}

TEST_CASE("checksum: one flipped bit in a bias verifies without a checksum and is refused with one") {
  Buffer f = fixture_policy();
  PolicyModel m;
  REQUIRE(load_policy(f.data(), f.size, &m).ok());
  const std::uint8_t* bias = reinterpret_cast<const std::uint8_t*>(m.mlp.layers[1].bias);
  const std::size_t at = static_cast<std::size_t>(bias - f.data()) + 3;  // the float's sign and exponent byte
  const float before = m.mlp.layers[1].bias[0];

  Buffer old = f;  // before: nothing sees the flip, and the policy acts with a bias of ~1e37
  old.data()[at] ^= 0x40;
  REQUIRE(load_policy(old.data(), old.size, &m).ok());
  CHECK(std::fabs(m.mlp.layers[1].bias[0]) > 1e30f * std::fabs(before));

  add_footer(f);  // after: the checksum refuses it
  f.data()[at] ^= 0x40;
  const Status s = load_policy(f.data(), f.size, &m);
  CHECK_FALSE(s.ok());
  CHECK(std::string(s.what()).find("checksum mismatch: the policy is damaged (stored crc32c") == 0);
}

TEST_CASE("checksum: every one of 4000 single-bit flips of a checksummed policy is refused with one line") {
  Buffer f = fixture_policy();
  add_footer(f);
  std::uint32_t x = 99;
  for (int trial = 0; trial < 4000; ++trial) {
    x = x * 1664525u + 1013904223u;
    const std::size_t bit = (static_cast<std::size_t>(x) >> 3) % (f.size * 8);
    Buffer b = f;
    b.data()[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    PolicyModel m;
    const Status s = load_policy(b.data(), b.size, &m);
    REQUIRE_MESSAGE(!s.ok(), "bit ", bit);
    CHECK(std::strlen(s.what()) > 0);
  }
}
