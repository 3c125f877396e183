// A policy written as C source for flash (tdgr/model_source.hpp, `tdgr-run embed`): the words in NAME.c
// are the file's bytes, NAME.h's sizes are the loader's and planner's for this model, and a model that
// does not verify, or a name that is not a C identifier, is refused with nothing written. Runs on every
// target the core builds for (the sizes must be the host's).
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tdgr/model_file.hpp"
#include "tdgr/model_source.hpp"
#include "tdgr/policy_inference.hpp"
#include "tdgr/policy_model.hpp"

using namespace tdgr;

namespace {

std::vector<std::uint64_t> read_fixture(std::size_t* size) {
  const std::string path = std::string(TDGR_CORE_FIXTURES) + "/policy.tdgrp";
  REQUIRE(file_size(path.c_str(), size).ok());
  std::vector<std::uint64_t> words(*size / 8 + 1);
  REQUIRE(read_file_into(path.c_str(), words.data(), words.size() * 8, size).ok());
  return words;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

// The value of `#define NAME <digits>u?` in a header; -1 if absent.
long long define_value(const std::string& header, const std::string& name) {
  const std::string key = "#define " + name + " ";
  const std::size_t at = header.find(key);
  if (at == std::string::npos) return -1;
  return std::strtoll(header.c_str() + at + key.size(), nullptr, 10);
}

}  // namespace

TEST_CASE("model source: the words are the file's bytes and the header's sizes are the plan's") {
  std::size_t size = 0;
  const std::vector<std::uint64_t> file = read_fixture(&size);
  const std::string dir = TDGR_CORE_TMP;
  REQUIRE(write_model_source(file.data(), size, "fixture_policy", dir.c_str(), "policy.tdgrp").ok());
  const std::string h = slurp(dir + "/fixture_policy.h"), c = slurp(dir + "/fixture_policy.c");
  PolicyModel m;
  REQUIRE(load_policy(file.data(), size, &m).ok());
  InferencePlan plan;
  REQUIRE(plan_policy_inference(m, &plan).ok());
  CHECK(define_value(h, "FIXTURE_POLICY_MODEL_BYTES") == static_cast<long long>(size));
  CHECK(define_value(h, "FIXTURE_POLICY_MODEL_ALIGNMENT") == 8);
  CHECK(define_value(h, "FIXTURE_POLICY_ARENA_BYTES") == static_cast<long long>(plan.arena_bytes));
  CHECK(define_value(h, "FIXTURE_POLICY_ARENA_ALIGNMENT") == 64);
  CHECK(define_value(h, "FIXTURE_POLICY_OBS_DIM") == m.obs_dim);
  CHECK(define_value(h, "FIXTURE_POLICY_ACTION_DIM") == m.action_dim);
  CHECK(define_value(h, "FIXTURE_POLICY_NUM_TASKS") == m.num_tasks);
  CHECK(h.find("extern const uint64_t fixture_policy_words[" + std::to_string((size + 7) / 8) + "];") !=
        std::string::npos);
  // The array read back, word by word (little-endian), is the file with its last word zero-padded.
  std::vector<std::uint8_t> bytes;
  for (std::size_t at = c.find("0x"); at != std::string::npos; at = c.find("0x", at + 18)) {
    const std::uint64_t w = std::strtoull(c.c_str() + at, nullptr, 16);
    for (int b = 0; b < 8; ++b) bytes.push_back(static_cast<std::uint8_t>(w >> (8 * b)));
  }
  REQUIRE(bytes.size() == (size + 7) / 8 * 8);
  CHECK(std::memcmp(bytes.data(), file.data(), size) == 0);
  for (std::size_t i = size; i < bytes.size(); ++i) CHECK(bytes[i] == 0);
  CHECK(c.size() < 3 * size);  // about 2.5 characters a byte (xxd -i: 6)
}

TEST_CASE("model source: a damaged model or a bad name is refused and nothing is written") {
  std::size_t size = 0;
  std::vector<std::uint64_t> file = read_fixture(&size);
  const std::string dir = TDGR_CORE_TMP;
  std::remove((dir + "/damaged.h").c_str());
  std::remove((dir + "/damaged.c").c_str());
  reinterpret_cast<unsigned char*>(file.data())[8] ^= 0x40;  // the file identifier, TDGP
  const Status damaged = write_model_source(file.data(), size, "damaged", dir.c_str(), "");
  CHECK(damaged.code == StatusCode::invalid_model);
  CHECK(std::string(damaged.what()).find("not a tdgr policy") != std::string::npos);
  CHECK(!exists(dir + "/damaged.h"));
  CHECK(!exists(dir + "/damaged.c"));
  for (const char* bad : {"9lives", "has-dash", "", "a b"}) {
    const Status s = write_model_source(file.data(), size, bad, dir.c_str(), "");
    CHECK(s.code == StatusCode::invalid_argument);
    CHECK(std::string(s.what()).find("expected a C identifier") != std::string::npos);
  }
  CHECK(is_c_identifier("tdgr_policy"));
  CHECK(is_c_identifier("_p2"));
  CHECK(!is_c_identifier(std::string(65, 'a').c_str()));
}

TEST_CASE("model source: a directory that cannot be written is a clear error") {
  std::size_t size = 0;
  const std::vector<std::uint64_t> file = read_fixture(&size);
  const Status s = write_model_source(file.data(), size, "p", "/nonexistent-tdgr-dir", "");
  CHECK(s.code == StatusCode::io_error);
  CHECK(std::string(s.what()).find("/nonexistent-tdgr-dir/p.h.tmp: cannot write") != std::string::npos);
}
