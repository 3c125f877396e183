// The runtime core on the fixture (tests/core/core_cases.hpp): a policy written by the trainer's exporter
// on the host, and the host's actions for 40 inputs. Here (the host, or aarch64 / armhf under qemu) the
// core must verify it, plan the same arena and reproduce the actions within 1e-6.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "aligned_arena.hpp"
#include "core/core_cases.hpp"
#include "schema/policy_generated.h"
#include "tdgr/model_file.hpp"
#include "tdgr/policy_inference.hpp"
#include "tdgr/policy_model.hpp"

using namespace tdgr;
using tdgr::test::Arena64;

namespace {

struct File {
  std::vector<std::uint64_t> words;  // 8-byte aligned
  std::size_t size = 0;
  const unsigned char* data() const { return reinterpret_cast<const unsigned char*>(words.data()); }
};

File read(const std::string& name) {
  const std::string path = std::string(TDGR_CORE_FIXTURES) + "/" + name;
  File f;
  REQUIRE(file_size(path.c_str(), &f.size).ok());
  f.words.resize(f.size / 8 + 1);
  const Status s = read_file_into(path.c_str(), f.words.data(), f.words.size() * 8, &f.size);
  INFO(s.what());
  REQUIRE(s.ok());
  return f;
}

// A verified model planned and bound to an arena of exactly the planned bytes.
InferencePlan planned(const PolicyModel& m) {
  InferencePlan plan;
  REQUIRE(plan_policy_inference(m, &plan).ok());
  return plan;
}
struct BoundPolicy {
  InferencePlan plan;
  Arena64 arena;
  PolicyInference inference;
  explicit BoundPolicy(const PolicyModel& m) : plan(planned(m)), arena(plan.arena_bytes) {
    REQUIRE(inference.init(m, arena.base, plan.arena_bytes).ok());
  }
};

}  // namespace

TEST_CASE("core: the fixture policy verifies and plans the arena the host planned") {
  const File policy = read("policy.tdgrp"), cases_file = read("cases.bin");
  test::CoreCases cases;
  REQUIRE(test::parse_core_cases(cases_file.data(), cases_file.size, &cases));
  PolicyModel m;
  const Status s = load_policy(policy.data(), policy.size, &m);
  INFO(s.what());
  REQUIRE(s.ok());
  CHECK(m.obs_dim == 39);
  CHECK(m.action_dim == 4);
  CHECK(m.num_tasks == 10);
  CHECK(m.mlp.num_layers == 3);
  CHECK(m.num_params == 49 * 64 + 64 + 64 * 64 + 64 + 64 * 4 + 4);
  CHECK(m.action_low != nullptr);

  InferencePlan plan;
  REQUIRE(plan_policy_inference(m, &plan).ok());
  // float32 activations at 64-byte offsets: the same bytes on every target.
  CHECK(plan.arena_bytes == cases.arena_bytes);
  CHECK(plan.arena_bytes == 784);  // input 196 bytes at 0, hidden 512 at 256, output 16 at 768
  CHECK(plan.arena_alignment == 64);
  CHECK(plan.model_bytes == policy.size);
  CHECK(plan.model_alignment == 8);
  REQUIRE(plan.num_parts == 3);
  CHECK(std::strcmp(plan.parts[0].tag, "activations: input") == 0);
  CHECK(std::strcmp(plan.parts[1].tag, "activations: hidden") == 0);
  CHECK(std::strcmp(plan.parts[2].tag, "activations: output") == 0);
}

TEST_CASE("core: actions equal the host's within 1e-6 on the fixture inputs") {
  const File policy = read("policy.tdgrp"), cases_file = read("cases.bin");
  test::CoreCases cases;
  REQUIRE(test::parse_core_cases(cases_file.data(), cases_file.size, &cases));
  PolicyModel m;
  REQUIRE(load_policy(policy.data(), policy.size, &m).ok());
  BoundPolicy bound(m);
  PolicyInference& inference = bound.inference;

  double max_diff = 0;
  int identical = 0, inside = 0;
  std::vector<float> obs(cases.obs_dim), expected(cases.action_dim), action(cases.action_dim);
  for (std::uint32_t c = 0; c < cases.count; ++c) {
    cases.obs(c, obs.data());
    cases.action(c, expected.data());
    REQUIRE(inference.act(static_cast<int>(cases.task(c)), obs.data(), action.data()));
    for (std::uint32_t k = 0; k < cases.action_dim; ++k) {
      CAPTURE(c);
      CAPTURE(k);
      CHECK(std::fabs(action[k] - expected[k]) <= 1e-6);
      max_diff = std::max(max_diff, std::fabs(static_cast<double>(action[k]) - expected[k]));
      inside += std::fabs(expected[k]) < 1.0f;
    }
    identical += std::memcmp(action.data(), expected.data(), action.size() * sizeof(float)) == 0;
  }
  // The comparison means something only if the actions are not all at the clip.
  CHECK(inside * 2 >= static_cast<int>(cases.count * cases.action_dim));
  MESSAGE(cases.count << " cases: max |host - here| = " << max_diff << ", " << identical << " bit-identical; "
                      << inside << " of " << cases.count * cases.action_dim << " actions inside the clip");
}

TEST_CASE("core: the int8 fixture acts with the host's bits on every target") {
  // policy_int8.tdgrp: policy.tdgrp's weights quantised per row by the trainer's export; cases_int8.bin:
  // the host's actions (AVX-512 VNNI) on the same inputs. Exact integer sums, one float order: equal bits.
  const File policy = read("policy_int8.tdgrp"), cases_file = read("cases_int8.bin");
  test::CoreCases cases;
  REQUIRE(test::parse_core_cases(cases_file.data(), cases_file.size, &cases));
  PolicyModel m;
  const Status s = load_policy(policy.data(), policy.size, &m);
  REQUIRE_MESSAGE(s.ok(), s.what());
  CHECK(m.root->schema_version() == kInt8PolicySchemaVersion);
  for (int i = 0; i < m.mlp.num_layers; ++i) CHECK(m.mlp.layers[i].quantized());
  BoundPolicy bound(m);
  CHECK(bound.plan.arena_bytes == cases.arena_bytes);
  std::vector<float> obs(cases.obs_dim), expected(cases.action_dim), action(cases.action_dim);
  int inside = 0;
  for (std::uint32_t c = 0; c < cases.count; ++c) {
    cases.obs(c, obs.data());
    cases.action(c, expected.data());
    REQUIRE(bound.inference.act(static_cast<int>(cases.task(c)), obs.data(), action.data()));
    CAPTURE(c);
    CHECK(std::memcmp(action.data(), expected.data(), action.size() * sizeof(float)) == 0);
    for (float e : expected) inside += std::fabs(e) < 1.0f;
  }
  CHECK(inside * 2 >= static_cast<int>(cases.count * cases.action_dim));
}

TEST_CASE("core: PolicyInference refuses a small or misaligned arena and a task out of range") {
  const File policy = read("policy.tdgrp");
  PolicyModel m;
  REQUIRE(load_policy(policy.data(), policy.size, &m).ok());
  InferencePlan plan;
  REQUIRE(plan_policy_inference(m, &plan).ok());
  Arena64 arena(plan.arena_bytes + 64);
  PolicyInference inference;
  Status s = inference.init(m, arena.base, plan.arena_bytes - 1);
  CHECK(!s.ok());
  CHECK(std::string(s.what()).find("needs " + std::to_string(plan.arena_bytes)) != std::string::npos);
  CHECK(!inference.init(m, arena.base + 4, plan.arena_bytes).ok());
  CHECK(!inference.init(PolicyModel{}, arena.base, plan.arena_bytes).ok());
  InferencePlan empty;
  CHECK(!plan_policy_inference(PolicyModel{}, &empty).ok());
  REQUIRE(inference.init(m, arena.base, plan.arena_bytes).ok());
  std::vector<float> obs(39, 0.1f), action(4, 7.0f);
  CHECK(!inference.act(-1, obs.data(), action.data()));
  CHECK(!inference.act(10, obs.data(), action.data()));
  CHECK(action[0] == 7.0f);  // untouched
  CHECK(inference.act(9, obs.data(), action.data()));
  for (float a : action) CHECK((a >= -1.0f && a <= 1.0f));
  // The one-hot: only the task's entry is set (the rest of the input zeroed on every step).
  const float* input = inference.buffers().input;
  for (int i = 39; i < 49; ++i) CHECK(input[i] == (i == 39 + 9 ? 1.0f : 0.0f));
  CHECK(inference.act(2, obs.data(), action.data()));
  for (int i = 39; i < 49; ++i) CHECK(input[i] == (i == 39 + 2 ? 1.0f : 0.0f));
}

TEST_CASE("core: a non-finite output is reported before clipping") {
  File policy = read("policy.tdgrp");
  PolicyModel m;
  REQUIRE(load_policy(policy.data(), policy.size, &m).ok());
  // The last layer's first row at the largest float: finite weights (the file verifies) whose product
  // with any positive hidden unit overflows to +inf, which the clip would turn into 1.
  const DenseLayerView& last = m.mlp.layers[m.mlp.num_layers - 1];
  const std::size_t at =
      static_cast<std::size_t>(reinterpret_cast<const unsigned char*>(last.weight) - policy.data());
  auto* bytes = reinterpret_cast<unsigned char*>(policy.words.data());
  const float big = std::numeric_limits<float>::max();
  for (int i = 0; i < last.in; ++i) std::memcpy(bytes + at + 4 * static_cast<std::size_t>(i), &big, 4);
  REQUIRE(load_policy(policy.data(), policy.size, &m).ok());
  BoundPolicy bound(m);
  PolicyInference& inference = bound.inference;
  std::vector<float> obs(39, 0.5f), action(4, 0.0f);
  CHECK(!inference.act(0, obs.data(), action.data()));
  CHECK(action[0] == 1.0f);  // clipped, but reported
}

TEST_CASE("core: the activations take the planned bytes after any part (as in the control loop's arena)") {
  const File policy = read("policy.tdgrp");
  PolicyModel m;
  REQUIRE(load_policy(policy.data(), policy.size, &m).ok());
  // The control loop lays its latency rings out first; the activations start at the next 64-byte boundary.
  Arena a = Arena::planning();
  a.allocate(100, 4, "before");
  lay_out_policy_buffers(a, m);
  InferencePlan plan;
  REQUIRE(plan_policy_inference(m, &plan).ok());
  CHECK(a.high_water() == 128 + plan.arena_bytes);
}

// Issue 22's first case: where long is 32 bits (armhf), 65536 x 65536 "expected" 0 weights, an empty
// weight vector verified, and the forward read far out of bounds. Run on every target, qemu-arm included.
TEST_CASE("core: a layer whose weight count needs more than 32 bits is refused on every target") {
  flatbuffers::FlatBufferBuilder b;
  std::vector<float> w0(static_cast<std::size_t>(49) * 65536, 0.0f), b0(65536, 0.0f), b1(65536, 0.0f);
  std::vector<flatbuffers::Offset<fb::DenseLayer>> layers;
  layers.push_back(
      fb::CreateDenseLayer(b, 49, 65536, fb::Activation::relu, b.CreateVector(w0), b.CreateVector(b0)));
  layers.push_back(fb::CreateDenseLayer(b, 65536, 65536, fb::Activation::relu,
                                        b.CreateVector(std::vector<float>{}), b.CreateVector(b1)));
  auto lv = b.CreateVector(layers);
  std::vector<flatbuffers::Offset<flatbuffers::String>> names;
  for (int i = 0; i < 10; ++i) names.push_back(b.CreateString("task" + std::to_string(i)));
  auto root =
      fb::CreatePolicy(b, kPolicySchemaVersion, b.CreateString("test"), 39, 4, b.CreateVector(names), 39, lv);
  b.FinishSizePrefixed(root, fb::PolicyIdentifier());
  std::vector<std::uint64_t> words(b.GetSize() / 8 + 1);
  std::memcpy(words.data(), b.GetBufferPointer(), b.GetSize());
  PolicyModel m;
  const Status s = load_policy(words.data(), b.GetSize(), &m);
  REQUIRE_FALSE(s.ok());
  CHECK(std::string(s.what()).find("layers[1].weight: expected 4294967296 numbers, found 0") !=
        std::string::npos);
}
