// Loading exported policies: a valid file round-trips, and every kind of malformed file (truncated at
// every length, random byte flips, wrong identifier or version, inconsistent shapes, non-finite numbers,
// an empty file, a directory) gives one clear status and no crash (the asan build runs these too).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "runtime/policy_test_util.hpp"
#include "schema/policy_generated.h"
#include "tdgr/model_file.hpp"
#include "tdgr/policy_model.hpp"
#include "tdgr/rng.hpp"

using namespace tdgr;
namespace fs = std::filesystem;

namespace {

// A small policy (49 -> 8 -> 4), small enough to truncate at every length.
const std::string& small_policy() {
  static const std::string bytes = [] {
    Learner l(test::learner_config({8}), 3);
    return test::policy_bytes(l);
  }();
  return bytes;
}

Status load(const std::string& bytes, PolicyModel* m) {
  test::AlignedBytes a(bytes);
  return load_policy(a.data(), a.size, m);
}

// A policy built field by field, to break one thing at a time.
struct Spec {
  std::uint32_t version = kPolicySchemaVersion;
  std::uint32_t obs_dim = 39, action_dim = 4, onehot_offset = 39;
  int tasks = 10;
  std::vector<std::uint32_t> dims{49, 6, 4};  // layer i maps dims[i] -> dims[i + 1]
  int weight_shortfall = 0;                   // layer 1's weight has this many numbers too few
  float poison = 0;                           // written into layer 0's weight[5] if non-zero
  float bias_poison = 0;                      // written into layer 1's bias[2] if non-zero
  int activation = 1;
  bool clip = true;
  float low = -1, high = 1;
  bool duplicate_task = false;  // tasks[3] named as tasks[1]
  const char* producer = "test";
  int success_count = 10;
  bool normalization = false;
  float norm_poison = 0;
  const char* identifier = "TDGP";
  std::uint8_t reset_obs = 0;  // provenance.reset_obs
};

std::string build(const Spec& s) {
  flatbuffers::FlatBufferBuilder b;
  std::vector<flatbuffers::Offset<fb::DenseLayer>> layers;
  for (std::size_t i = 0; i + 1 < s.dims.size(); ++i) {
    std::vector<float> w(static_cast<std::size_t>(s.dims[i]) * s.dims[i + 1], 0.01f);
    std::vector<float> bias(s.dims[i + 1], 0.0f);
    if (i == 1) w.resize(w.size() - static_cast<std::size_t>(s.weight_shortfall));
    if (i == 0 && s.poison != 0) w[5] = s.poison;
    if (i == 1 && s.bias_poison != 0) bias[2] = s.bias_poison;
    const bool last = i + 2 == s.dims.size();
    layers.push_back(fb::CreateDenseLayer(b, s.dims[i], s.dims[i + 1],
                                          static_cast<fb::Activation>(last ? 0 : s.activation),
                                          b.CreateVector(w), b.CreateVector(bias)));
  }
  auto lv = b.CreateVector(layers);
  std::vector<flatbuffers::Offset<flatbuffers::String>> names;
  for (int i = 0; i < s.tasks; ++i)
    names.push_back(b.CreateString("task" + std::to_string(s.duplicate_task && i == 3 ? 1 : i)));
  auto tv = b.CreateVector(names);
  flatbuffers::Offset<fb::Affine> norm = 0;
  if (s.normalization) {
    std::vector<float> scale(s.dims[0], 1.0f), offset(s.dims[0], 0.0f);
    if (s.norm_poison != 0) offset[3] = s.norm_poison;
    norm = fb::CreateAffine(b, b.CreateVector(scale), b.CreateVector(offset));
  }
  flatbuffers::Offset<flatbuffers::Vector<float>> lo = 0, hi = 0;
  if (s.clip) {
    lo = b.CreateVector(std::vector<float>(s.action_dim, s.low));
    hi = b.CreateVector(std::vector<float>(s.action_dim, s.high));
  }
  auto succ = b.CreateVector(std::vector<float>(static_cast<std::size_t>(s.success_count), 0.5f));
  auto prov = fb::CreateProvenance(b, 0, 0, 0, 0, 1, 1, 0, 1, 200, succ, s.reset_obs);
  auto root = fb::CreatePolicy(b, s.version, b.CreateString(s.producer), s.obs_dim, s.action_dim, tv,
                               s.onehot_offset, lv, norm, 0, lo, hi, prov);
  b.FinishSizePrefixed(root, s.identifier);
  return std::string(reinterpret_cast<const char*>(b.GetBufferPointer()), b.GetSize());
}

std::string load_error(const Spec& s) {
  PolicyModel m;
  const Status st = load(build(s), &m);
  CHECK(!st.ok());
  CHECK(m.root == nullptr);
  return st.what();
}

}  // namespace

TEST_CASE("policy file: a valid file loads, with its weights used in place") {
  Learner l(test::learner_config({16, 16}), 5);
  const std::string bytes = test::policy_bytes(l);
  test::AlignedBytes a(bytes);
  PolicyModel m;
  const Status s = load_policy(a.data(), a.size, &m);
  REQUIRE_MESSAGE(s.ok(), s.what());
  CHECK(m.obs_dim == 39);
  CHECK(m.action_dim == 4);
  CHECK(m.num_tasks == 10);
  CHECK(m.onehot_offset == 39);
  CHECK(m.input_dim() == 49);
  CHECK(m.mlp.num_layers == 3);
  CHECK(m.num_params == l.num_params());
  CHECK(m.weight_bytes == static_cast<std::size_t>(l.num_params()) * 4);
  CHECK(m.action_low != nullptr);
  CHECK(m.task_index("push") == 6);
  CHECK(m.task_index("push-v2") == 6);
  CHECK(m.task_index("pus") == -1);
  CHECK(m.trainer_success(0) == doctest::Approx(0.5));
  CHECK(m.trainer_success(1) < 0);
  const MlpView v = l.view();
  for (int i = 0; i < m.mlp.num_layers; ++i) {
    CHECK(m.mlp.layers[i].in == v.layers[i].in);
    CHECK(m.mlp.layers[i].activation == v.layers[i].activation);
    // In place: the weights point into the caller's buffer.
    const auto* w = reinterpret_cast<const unsigned char*>(m.mlp.layers[i].weight);
    CHECK(w >= static_cast<const unsigned char*>(a.data()));
    CHECK(w < static_cast<const unsigned char*>(a.data()) + a.size);
    CHECK(std::equal(v.layers[i].weight, v.layers[i].weight + v.layers[i].in * v.layers[i].out,
                     m.mlp.layers[i].weight));
  }
  // 64-byte aligned weight blocks in a 64-byte aligned buffer.
  std::vector<std::uint64_t> aligned(bytes.size() / 8 + 16);
  auto* base = reinterpret_cast<unsigned char*>(aligned.data());
  base += (64 - reinterpret_cast<std::uintptr_t>(base) % 64) % 64;
  std::memcpy(base, bytes.data(), bytes.size());
  REQUIRE(load_policy(base, bytes.size(), &m).ok());
  for (int i = 0; i < m.mlp.num_layers; ++i)
    CHECK(reinterpret_cast<std::uintptr_t>(m.mlp.layers[i].weight) % 64 == 0);
}

TEST_CASE("policy file: truncated at every length") {
  const std::string& bytes = small_policy();
  REQUIRE(bytes.size() > 1000);
  PolicyModel m;
  REQUIRE(load(bytes, &m).ok());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const Status s = load(bytes.substr(0, n), &m);
    if (n == bytes.size() - kChecksumFooterBytes) {  // just the footer cut off: a whole, unverified file
      CHECK_MESSAGE(s.ok(), s.what());
      CHECK(m.checksum.state == ChecksumCheck::absent);
      continue;
    }
    CHECK_MESSAGE(!s.ok(), "length ", n);
    CHECK(std::strlen(s.what()) > 0);
  }
}

TEST_CASE("policy file: random byte flips never crash, and what loads is usable") {
  // Without its checksum footer (a file written before checksums), so that flips reach the verifier and
  // the loader's checks instead of stopping at the checksum.
  const std::string bytes = small_policy().substr(0, small_policy().size() - kChecksumFooterBytes);
  Rng rng(11);
  int accepted = 0;
  std::vector<float> scratch(2 * kMaxPolicyDim);
  for (int trial = 0; trial < 3000; ++trial) {
    std::string b = bytes;
    const int flips = 1 + static_cast<int>(rng.next_u64() % 4);
    for (int f = 0; f < flips; ++f)
      b[rng.next_u64() % b.size()] ^= static_cast<char>(1 + rng.next_u64() % 255);
    test::AlignedBytes a(b);
    PolicyModel m;
    const Status s = load_policy(a.data(), a.size, &m);
    if (!s.ok()) {
      CHECK(std::strlen(s.what()) > 0);
      continue;
    }
    ++accepted;
    // A file that verifies is safe to run: every view lies inside the buffer.
    REQUIRE(m.mlp.scratch_floats() <= scratch.size());
    std::vector<float> in(static_cast<std::size_t>(m.input_dim()), 0.1f),
        out(static_cast<std::size_t>(m.action_dim));
    mlp_forward(m.mlp, in.data(), out.data(), scratch.data());
  }
  MESSAGE("byte flips: " << accepted << " of 3000 still verify (flips in weights or padding)");
}

TEST_CASE("policy file: any byte flip of a checksummed file is refused before the body is read") {
  const std::string& bytes = small_policy();
  PolicyModel m;
  REQUIRE(load(bytes, &m).ok());
  CHECK(m.checksum.state == ChecksumCheck::verified);
  Rng rng(12);
  for (int trial = 0; trial < 2000; ++trial) {
    std::string b = bytes;
    b[rng.next_u64() % b.size()] ^= static_cast<char>(1 + rng.next_u64() % 255);
    REQUIRE_FALSE(load(b, &m).ok());
  }
  // A flip in the payload is named as damage, not as a malformed file.
  std::string b = bytes;
  b[bytes.size() / 2] ^= 1;
  CHECK(std::string(load(b, &m).what()).find("checksum mismatch: the policy is damaged") == 0);
  // Eight bytes that are not a footer are trailing data.
  b = bytes;
  std::memcpy(&b[b.size() - 4], "XXXX", 4);
  CHECK(std::string(load(b, &m).what()).find("trailing data: 8 bytes after the policy") == 0);
}

TEST_CASE("policy file: wrong identifier, version, and foreign files") {
  Spec s;
  CHECK(load_error([] {
          Spec x;
          x.identifier = "TDGC";
          return x;
        }())
            .find("not a tdgr policy") != std::string::npos);
  s.version = 4;
  CHECK(load_error(s).find("schema_version: expected 1 .. 3, found 4") != std::string::npos);
  PolicyModel m;
  const Status text = load("this is not a FlatBuffer, just text long enough to pass size checks", &m);
  CHECK(std::string(text.what()).find("not a tdgr policy") != std::string::npos);
  const Status empty = load("", &m);
  CHECK(std::string(empty.what()).find("empty file") != std::string::npos);
  // Misaligned buffers are refused, not read.
  test::AlignedBytes a(small_policy());
  std::vector<unsigned char> shifted(a.size + 8);
  std::memcpy(shifted.data() + 1, a.data(), a.size);
  const Status mis = load_policy(shifted.data() + 1, a.size, &m);
  CHECK(std::string(mis.what()).find("aligned") != std::string::npos);
  // The same valid spec loads (so each case below breaks only what it names).
  REQUIRE(load(build(Spec{}), &m).ok());
}

TEST_CASE("policy file: inconsistent shapes") {
  auto with = [](auto edit) {
    Spec s;
    edit(s);
    return load_error(s);
  };
  CHECK(with([](Spec& s) {
          s.weight_shortfall = 3;
        }).find("layers[1].weight: expected 24 numbers, found 21") != std::string::npos);
  CHECK(with([](Spec& s) {
          s.dims = {49, 6, 4};
          s.obs_dim = 40;
          s.onehot_offset = 40;
        }).find("expected obs_dim + tasks = 50") != std::string::npos);
  CHECK(with([](Spec& s) { s.action_dim = 3; }).find("action_dim = 3") != std::string::npos);
  CHECK(with([](Spec& s) { s.tasks = 9; }).find("obs_dim + tasks = 48") != std::string::npos);
  CHECK(with([](Spec& s) { s.onehot_offset = 12; }).find("onehot_offset") != std::string::npos);
  CHECK(with([](Spec& s) { s.success_count = 3; }).find("trainer_success") != std::string::npos);
  CHECK(with([](Spec& s) { s.activation = 9; }).find("activation: unknown value 9") != std::string::npos);
  CHECK(with([](Spec& s) { s.dims = {49, 0, 4}; }).find("out of range") != std::string::npos);
  CHECK(with([](Spec& s) { s.dims = {49}; }).find("layers: expected 1 ..") != std::string::npos);
  CHECK(with([](Spec& s) { s.low = 2; }).find("action_low[0] >= action_high[0]") != std::string::npos);
  // well-formed and still wrong (issue 22, case 8)
  CHECK(with([](Spec& s) {
          s.low = 1e30f;
          s.high = 1e30f;
        }).find("action_low[0] >= action_high[0]: a clip box needs room") != std::string::npos);
  CHECK(with([](Spec& s) {
          s.low = -1e30f;
          s.high = 1e30f;
        }).find("expected within +-1e+06") != std::string::npos);
  CHECK(with([](Spec& s) { s.duplicate_task = true; }).find("tasks[3]: 'task1' again (tasks[1])") !=
        std::string::npos);
  CHECK(with([](Spec& s) {
          s.tasks = 0;
          s.dims = {39, 6, 4};
          s.success_count = 0;
        }).find("tasks: at least one task") != std::string::npos);
  CHECK(with([](Spec& s) {
          s.producer = "tdgr \x1b]0;owned\x07";
        }).find("producer: a control character at byte 5") != std::string::npos);
  CHECK(with([](Spec& s) { s.obs_dim = 0; }).find("obs_dim: expected 1") != std::string::npos);
  CHECK(with([](Spec& s) {
          s.reset_obs = 2;
        }).find("provenance.reset_obs: expected 0 (fresh) or 1 (metaworld), found 2") != std::string::npos);
}

TEST_CASE("policy file: the trainer's reset mode is read from the provenance, fresh when absent") {
  for (std::uint8_t v : {std::uint8_t{0}, std::uint8_t{1}}) {
    Spec s;
    s.reset_obs = v;
    const std::string bytes = build(s);
    test::AlignedBytes a(bytes);
    PolicyModel m;
    const Status st = load_policy(a.data(), a.size, &m);
    REQUIRE_MESSAGE(st.ok(), st.what());
    CHECK(m.reset_obs == (v == 1 ? ResetObs::metaworld : ResetObs::fresh));
  }
  // the trainer's export writes it (FlatBuffers leaves the default out, so a fresh file is byte for byte
  // what an export before the field wrote: scripts/compare-binaries.sh compares exports)
  Learner l(test::learner_config({16, 16}), 5);
  PolicyProvenance p = test::test_provenance();
  const std::string fresh = policy_file_bytes(l.view(), p);
  p.reset_obs = ResetObs::metaworld;
  const std::string metaworld = policy_file_bytes(l.view(), p);
  CHECK(metaworld != fresh);
  for (const std::string* bytes : {&fresh, &metaworld}) {
    test::AlignedBytes a(*bytes);
    PolicyModel m;
    REQUIRE(load_policy(a.data(), a.size, &m).ok());
    CHECK(m.reset_obs == (bytes == &metaworld ? ResetObs::metaworld : ResetObs::fresh));
  }
}

TEST_CASE("policy file: non-finite numbers") {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  Spec s;
  s.poison = nan;
  CHECK(load_error(s).find("layers[0].weight[5]: not a finite number") != std::string::npos);
  s.poison = -inf;
  CHECK(load_error(s).find("layers[0].weight[5]: not a finite number") != std::string::npos);
  s = Spec{};
  s.bias_poison = inf;
  CHECK(load_error(s).find("layers[1].bias[2]: not a finite number") != std::string::npos);
  s = Spec{};
  s.normalization = true;
  PolicyModel m;
  REQUIRE(load(build(s), &m).ok());
  CHECK(m.input_scale != nullptr);
  s.norm_poison = nan;
  CHECK(load_error(s).find("input_normalization.offset[3]: not a finite number") != std::string::npos);
}

TEST_CASE("policy file: empty files, directories and missing files on disk") {
  const std::string dir = std::string(TDGR_TEST_TMP) + "/policy-files";
  fs::create_directories(dir + "/a-directory.tdgrp");
  std::ofstream(dir + "/empty.tdgrp").close();
  std::size_t size = 1;
  Status s = file_size((dir + "/a-directory.tdgrp").c_str(), &size);
  CHECK(std::string(s.what()).find("is a directory") != std::string::npos);
  s = file_size((dir + "/empty.tdgrp").c_str(), &size);
  CHECK(std::string(s.what()).find("empty file") != std::string::npos);
  s = file_size((dir + "/missing.tdgrp").c_str(), &size);
  CHECK(std::string(s.what()).find("cannot open") != std::string::npos);
  {
    std::ofstream f(dir + "/ok.tdgrp", std::ios::binary);
    f << small_policy();
  }
  std::vector<std::uint64_t> buf(small_policy().size() / 8 + 1);
  s = read_file_into((dir + "/ok.tdgrp").c_str(), buf.data(), 16, &size);
  CHECK(std::string(s.what()).find("do not fit") != std::string::npos);
  CHECK(size == small_policy().size());
  s = read_file_into((dir + "/ok.tdgrp").c_str(), buf.data(), buf.size() * 8, &size);
  REQUIRE(s.ok());
  PolicyModel m;
  CHECK(load_policy(buf.data(), size, &m).ok());
}
