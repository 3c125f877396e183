// int8 policies (issue 18): the export's per-row symmetric quantiser (trainer/quantize.hpp), the int8
// forward (tdgr/mlp.hpp) against its definition written out here, exactly (the AVX-512 VNNI kernel of a
// native build and the plain loop must give the same integers; the cross builds compare the committed
// int8 fixture bit for bit), its distance to the float policy, and the loader's refusals.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "runtime/policy_test_util.hpp"
#include "schema/policy_generated.h"
#include "tdgr/checksum.hpp"
#include "tdgr/mlp.hpp"
#include "tdgr/policy_inference.hpp"
#include "tdgr/policy_model.hpp"
#include "tdgr/rng.hpp"
#include "trainer/quantize.hpp"

using namespace tdgr;

namespace {

// The int8 forward by its definition, one layer: the input quantised symmetrically (half away from
// zero), exact integer sums, then float scaling in the documented order.
void reference_int8_layer(const DenseLayerView& l, const float* x, float* y) {
  float amax = 0.0f;
  for (int j = 0; j < l.in; ++j) amax = std::max(amax, std::fabs(x[j]));
  std::vector<int> xq(static_cast<std::size_t>(l.in), 0);
  if (amax > 0.0f) {
    const float inv = 127.0f / amax;
    for (int j = 0; j < l.in; ++j) {
      const volatile float v = x[j] * inv;
      xq[static_cast<std::size_t>(j)] =
          std::clamp(static_cast<int>(v >= 0.0f ? v + 0.5f : v - 0.5f), -127, 127);
    }
  }
  const float x_scale = amax > 0.0f ? amax / 127.0f : 0.0f;
  for (int r = 0; r < l.out; ++r) {
    long long acc = 0;
    for (int j = 0; j < l.in; ++j)
      acc += static_cast<long long>(l.weight_q[static_cast<std::size_t>(r) * l.in + j]) *
             xq[static_cast<std::size_t>(j)];
    // volatile: the product rounded to float before the bias is added, as the core (built with
    // -ffp-contract=off) does; this file may be compiled with fused multiply-adds.
    volatile float product =
        static_cast<float>(static_cast<std::int32_t>(acc)) * (x_scale * l.weight_scale[r]);
    float v = product + l.bias[r];
    if (l.activation == Activation::relu) v = std::max(v, 0.0f);
    y[r] = v;
  }
}

// A one-layer 49 -> 4 policy built field by field, for the loader's refusals.
struct OneLayer {
  std::uint32_t version = kInt8PolicySchemaVersion;
  bool float_weight = false, int8_weight = true, owner = false;
  std::int8_t first_q = 5;
  float first_scale = 0.01f;
};
test::AlignedBytes one_layer_policy(const OneLayer& o) {
  flatbuffers::FlatBufferBuilder b;
  const int in = 49, out = 4, n = in * out;
  std::vector<float> w(n, 0.1f), bias(out, 0.0f), scale(out, 0.01f);
  std::vector<std::int8_t> q(n, 3);
  q[0] = o.first_q;
  scale[0] = o.first_scale;
  std::vector<std::uint8_t> owner(n, 0);
  auto layer =
      fb::CreateDenseLayer(b, in, out, fb::Activation::none, o.float_weight ? b.CreateVector(w) : 0,
                           b.CreateVector(bias), o.owner ? b.CreateVector(owner) : 0,
                           o.int8_weight ? b.CreateVector(q) : 0, o.int8_weight ? b.CreateVector(scale) : 0);
  std::vector<flatbuffers::Offset<flatbuffers::String>> tasks;
  for (int k = 0; k < 10; ++k) tasks.push_back(b.CreateString("task" + std::to_string(k)));
  std::vector<flatbuffers::Offset<fb::DenseLayer>> layers{layer};
  auto root = fb::CreatePolicy(b, o.version, b.CreateString("test"), 39, 4, b.CreateVector(tasks), 39,
                               b.CreateVector(layers));
  fb::FinishSizePrefixedPolicyBuffer(b, root);
  std::string bytes(reinterpret_cast<const char*>(b.GetBufferPointer()), b.GetSize());
  std::uint8_t footer[kChecksumFooterBytes];
  write_checksum_footer(crc32c(bytes.data(), bytes.size()), footer);
  bytes.append(reinterpret_cast<const char*>(footer), sizeof footer);
  return test::AlignedBytes(bytes);
}

std::string load_error(const OneLayer& o) {
  const test::AlignedBytes f = one_layer_policy(o);
  PolicyModel m;
  return load_policy(f.data(), f.size, &m).what();
}

}  // namespace

TEST_CASE("quantize: per-row symmetric scales, values in -127 .. 127, error at most half a step") {
  Rng rng(3);
  const int rows = 7, cols = 33;
  std::vector<float> w(rows * cols);
  for (float& v : w) v = static_cast<float>(rng.uniform(-2.0, 2.0));
  for (int c = 0; c < cols; ++c) w[2 * cols + c] = 0.0f;  // a row of zeros
  w[5 * cols + 4] = -3.5f;                                // a row whose largest magnitude is negative
  const QuantizedRows q = quantize_rows_symmetric(w.data(), rows, cols);
  for (int r = 0; r < rows; ++r) {
    float amax = 0.0f;
    for (int c = 0; c < cols; ++c) amax = std::max(amax, std::fabs(w[r * cols + c]));
    CHECK(q.scale[r] == amax / 127.0f);
    for (int c = 0; c < cols; ++c) {
      const int v = q.q[r * cols + c];
      CHECK(v >= -127);
      CHECK(v <= 127);
      CHECK(std::fabs(v * q.scale[r] - w[r * cols + c]) <= 0.5f * q.scale[r] * 1.0001f);
    }
  }
  CHECK(q.scale[2] == 0.0f);
  CHECK(q.q[5 * cols + 4] == -127);
}

TEST_CASE("int8 policy: the forward is its definition exactly, a quarter of the bytes, close to float") {
  Learner learner(test::learner_config({256, 256}), 11);
  const std::string float_bytes = policy_file_bytes(learner.view(), test::test_provenance());
  const std::string int8_bytes = policy_file_bytes(learner.view(), test::test_provenance(), {}, true);
  const test::AlignedBytes ff(float_bytes), fq(int8_bytes);
  PolicyModel mf, mq;
  REQUIRE(load_policy(ff.data(), ff.size, &mf).ok());
  const Status s = load_policy(fq.data(), fq.size, &mq);
  REQUIRE_MESSAGE(s.ok(), s.what());
  CHECK(mq.root->schema_version() == kInt8PolicySchemaVersion);
  CHECK(mq.num_params == mf.num_params);
  CHECK(static_cast<double>(fq.size) < 0.27 * static_cast<double>(ff.size));
  CHECK(static_cast<double>(mq.weight_bytes) < 0.27 * static_cast<double>(mf.weight_bytes));
  for (int i = 0; i < mq.mlp.num_layers; ++i) CHECK(mq.mlp.layers[i].quantized());

  InferencePlan pf, pq;
  REQUIRE(plan_policy_inference(mf, &pf).ok());
  REQUIRE(plan_policy_inference(mq, &pq).ok());
  CHECK(pq.arena_bytes >= pf.arena_bytes);  // room for the int8 input
  std::vector<float> scratch(mq.mlp.scratch_floats());
  std::vector<float> sf(mf.mlp.scratch_floats());
  Rng rng(5);
  double max_diff = 0.0;
  for (int c = 0; c < 200; ++c) {
    std::vector<float> x(static_cast<std::size_t>(mq.input_dim()));
    for (float& v : x) v = static_cast<float>(rng.uniform(-1.5, 1.5));
    if (c == 0) std::fill(x.begin(), x.end(), 0.0f);  // the all-zero input: scale 0, output the biases
    float y[4], yf[4];
    mlp_forward(mq.mlp, x.data(), y, scratch.data());
    mlp_forward(mf.mlp, x.data(), yf, sf.data());
    // The definition, layer by layer.
    std::vector<float> a = x, b;
    for (int i = 0; i < mq.mlp.num_layers; ++i) {
      b.assign(static_cast<std::size_t>(mq.mlp.layers[i].out), 0.0f);
      reference_int8_layer(mq.mlp.layers[i], a.data(), b.data());
      a = b;
    }
    for (int k = 0; k < 4; ++k) {
      CHECK(y[k] == a[static_cast<std::size_t>(k)]);  // bit for bit
      max_diff = std::max(max_diff, static_cast<double>(std::fabs(y[k] - yf[k])));
    }
  }
  MESSAGE("int8 vs float32, untrained 49 -> 256 x 2 -> 4: max |difference| " << max_diff);
  CHECK(max_diff < 0.05);
  // A non-finite input stays non-finite (the control loop's fault path sees it).
  std::vector<float> bad(static_cast<std::size_t>(mq.input_dim()), 0.5f);
  bad[3] = std::nanf("");
  float y[4];
  mlp_forward(mq.mlp, bad.data(), y, scratch.data());
  CHECK(!std::isfinite(y[0]));
}

TEST_CASE("int8 policy: the loader refuses what a symmetric int8 layer cannot be") {
  CHECK(load_error(OneLayer{}) == std::string(""));
  OneLayer o;
  o.first_q = -128;
  CHECK(load_error(o) == "layers[0].weight_q[0]: -128, outside the symmetric range -127 .. 127");
  o = OneLayer{};
  o.first_scale = -0.5f;
  CHECK(load_error(o) == "layers[0].weight_scale[0]: expected a scale >= 0, found -0.5");
  o = OneLayer{};
  o.first_scale = std::nanf("");
  CHECK(load_error(o) == "layers[0].weight_scale[0]: not a finite number");
  o = OneLayer{};
  o.version = kMaskedPolicySchemaVersion;
  CHECK(load_error(o) == "layers[0].weight_q: int8 weights need schema_version 3, found 2");
  o = OneLayer{};
  o.float_weight = true;
  CHECK(load_error(o) == "layers[0]: both weight and weight_q (a layer has one of them)");
  o = OneLayer{};
  o.owner = true;
  CHECK(load_error(o) == "layers[0].owner: owner masks are not supported with int8 weights");
  o = OneLayer{};
  o.int8_weight = false;
  CHECK(load_error(o) == "layers[0].weight: missing");
  o = OneLayer{};
  o.version = 4;
  CHECK(load_error(o) == "schema_version: expected 1 .. 3, found 4");
}

TEST_CASE("int8 export refuses a masked (PackNet) policy") {
  Learner learner(test::learner_config({16}), 1);
  CHECK_THROWS_WITH_AS(
      policy_file_bytes(learner.view(), test::test_provenance(), std::vector<int>(10, 1), true),
      doctest::Contains("cannot be exported as int8"), std::runtime_error);
}
