// PackNet's ownership: pruning takes the smallest free weights, a stage never changes an earlier stage's
// weights (nor, after the first, a bias), a task acts with exactly the weights of stages up to its own,
// the exported policy carries the masks and the runtime acts as the trainer evaluates, and a mask that
// disagrees with its weights is refused on load.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "runtime/policy_test_util.hpp"
#include "schema/policy_generated.h"
#include "tdgr/policy_inference.hpp"
#include "tdgr/rng.hpp"
#include "trainer/export.hpp"
#include "trainer/random_samples.hpp"
#include "trainer/regularizers/packnet_masks.hpp"
#include "trainer/train_loop.hpp"

using namespace tdgr;

namespace {

using test::random_samples;

LearnerConfig small_learner() { return test::small_learner({12, 10}); }

std::vector<nn::Matrix<float>> values(Learner& l) {
  std::vector<nn::Matrix<float>> v;
  for (const nn::Param<float>* p : l.params()) v.push_back(p->value);
  return v;
}

// One PackNet stage on data: train, prune, retrain, finish (as methods/packnet.cpp).
void packnet_stage(Learner& l, PackNetMasks& masks, const SampleSet& data, int stage, double prune) {
  const AfterStep keep = [&](Learner& x) { masks.keep_frozen(x); };
  masks.begin(l, stage, PackNetMasks::Phase::train);
  train_epochs(l, data, 3, 16, 10 + static_cast<std::uint64_t>(stage), {}, LrSchedule::Constant, {}, keep);
  masks.prune(l, stage, prune);
  masks.begin(l, stage, PackNetMasks::Phase::retrain);
  train_epochs(l, data, 2, 16, 20 + static_cast<std::uint64_t>(stage), {}, LrSchedule::Constant, {}, keep);
  masks.finish_stage(stage, stage, 10);
}

}  // namespace

TEST_CASE(
    "packnet: each stage prunes the smallest free weights and leaves earlier stages' weights bit-identical") {
  Learner l(small_learner(), 3);
  Rng rng(4);
  PackNetMasks masks;
  const double prune[] = {0.5, 0.75, 0.75};
  std::vector<std::vector<nn::Matrix<float>>> after;  // the learner after each stage
  for (int s = 0; s < 3; ++s) {
    const SampleSet data = random_samples(64, rng);
    const std::vector<nn::Matrix<float>> before = values(l);
    // free weights before this stage, per layer
    std::vector<long> free_before;
    for (int k = 0; k < masks.num_layers(); ++k)
      free_before.push_back(std::count(masks.owner(k).begin(), masks.owner(k).end(), kUnownedWeight));
    packnet_stage(l, masks, data, s, prune[s]);
    after.push_back(values(l));
    const nn::ParamList<float> params = l.params();
    int layer = 0;
    for (size_t i = 0; i < params.size(); ++i) {
      const bool weight = params[i]->name.find(".weight") != std::string::npos;
      if (!weight) {
        // biases: trained at the first stage only
        if (s > 0) CHECK(params[i]->value == before[i]);
        if (s == 0) CHECK(params[i]->value != before[i]);
        continue;
      }
      const std::vector<std::uint8_t>& own = masks.owner(layer);
      const long n = static_cast<long>(own.size());
      const long free_now = std::count(own.begin(), own.end(), kUnownedWeight);
      const long was_free = s == 0 ? n : free_before[static_cast<size_t>(layer)];
      CHECK(free_now == std::lround(prune[s] * static_cast<double>(was_free)));
      long own_count = 0, changed = 0;
      for (long j = 0; j < n; ++j) {
        const float w = params[i]->value.data()[j];
        if (own[static_cast<size_t>(j)] == kUnownedWeight) CHECK(w == 0.0f);   // pruned: zero, and free
        if (own[static_cast<size_t>(j)] < s) CHECK(w == before[i].data()[j]);  // earlier stages: untouched
        if (own[static_cast<size_t>(j)] == s) {
          ++own_count;
          changed += w != before[i].data()[j];  // this stage's: trained (a dead unit's row may not move)
        }
      }
      CHECK(own_count > 0);
      CHECK(changed > own_count * 3 / 4);
      ++layer;
    }
    // every stage's own weights survive all later stages bit for bit
    for (int earlier = 0; earlier < s; ++earlier)
      for (size_t i = 0, k = 0; i < params.size(); ++i) {
        if (params[i]->name.find(".weight") == std::string::npos) continue;
        const std::vector<std::uint8_t>& own = masks.owner(static_cast<int>(k++));
        for (size_t j = 0; j < own.size(); ++j)
          if (own[j] == earlier)
            REQUIRE(after[static_cast<size_t>(s)][i].data()[j] ==
                    after[static_cast<size_t>(earlier)][i].data()[j]);
      }
  }
  CHECK(masks.owned_share(0) == doctest::Approx(0.5).epsilon(0.02));
  CHECK(masks.owned_share(1) == doctest::Approx(0.125).epsilon(0.05));
  const PolicyMasks pm = masks.policy_masks();
  CHECK(pm.task_owner_limit == std::vector<int>{0, 1, 2, 2, 2, 2, 2, 2, 2, 2});  // unlearnt: all so far
}

TEST_CASE(
    "packnet: a task's forward is the network with later stages' weights zeroed, in trainer and runtime "
    "alike") {
  Learner l(small_learner(), 5);
  Rng rng(6);
  PackNetMasks masks;
  for (int s = 0; s < 3; ++s) packnet_stage(l, masks, random_samples(48, rng), s, s == 0 ? 0.5 : 0.75);
  const PolicyMasks pm = masks.policy_masks();
  const MlpView masked = with_masks(l.view(), pm);
  const std::string bytes = policy_file_bytes(masked, test::test_provenance(), pm.task_owner_limit);
  test::AlignedBytes file(bytes);
  PolicyModel m;
  const Status st = load_policy(file.data(), file.size, &m);
  REQUIRE_MESSAGE(st.ok(), st.what());
  CHECK(m.masked());
  CHECK(m.root->schema_version() == kMaskedPolicySchemaVersion);
  std::vector<float> scratch(masked.scratch_floats() + 64), x(49), a(4), b(4), zeroed_out(4);
  for (int task : {0, 1, 2, 7}) {
    const int limit = pm.task_owner_limit[static_cast<size_t>(task)];
    CHECK(m.owner_limit(task) == limit);
    // the same network with every weight owned above the limit set to zero, through the same kernel
    std::vector<std::vector<float>> zeroed(static_cast<size_t>(masked.num_layers));
    std::vector<std::vector<std::uint8_t>> all_owned(static_cast<size_t>(masked.num_layers));
    MlpView z = masked;
    for (int i = 0; i < masked.num_layers; ++i) {
      const DenseLayerView& d = masked.layers[i];
      auto& w = zeroed[static_cast<size_t>(i)];
      w.assign(d.weight, d.weight + d.in * d.out);
      for (size_t j = 0; j < w.size(); ++j)
        if (d.owner[j] > limit) w[j] = 0.0f;
      all_owned[static_cast<size_t>(i)].assign(w.size(), 0);
      z.layers[i].weight = w.data();
      z.layers[i].owner = all_owned[static_cast<size_t>(i)].data();
    }
    for (int trial = 0; trial < 5; ++trial) {
      for (float& v : x) v = static_cast<float>(rng.uniform(-1, 1));
      std::fill(x.begin() + 39, x.end(), 0.0f);
      x[static_cast<size_t>(39 + task)] = 1.0f;
      mlp_forward(masked, x.data(), a.data(), scratch.data(), limit);
      mlp_forward(z, x.data(), zeroed_out.data(), scratch.data(), limit);
      CHECK(a == zeroed_out);
      // the runtime's step on the loaded file (no normalisation; clipped to [-1, 1])
      PolicyBuffers pb{x.data(), scratch.data(), b.data()};
      std::vector<float> action(4);
      policy_step(m, task, pb, action.data());
      for (int k = 0; k < 4; ++k)
        CHECK(action[static_cast<size_t>(k)] == std::clamp(a[static_cast<size_t>(k)], -1.0f, 1.0f));
    }
  }
  // a task that acts with fewer stages really computes something else
  for (float& v : x) v = 0.3f;
  mlp_forward(masked, x.data(), a.data(), scratch.data(), 0);
  mlp_forward(masked, x.data(), b.data(), scratch.data(), 2);
  CHECK(a != b);
}

TEST_CASE("packnet: masks survive a checkpoint, and malformed mask files are refused with the field named") {
  Learner l(small_learner(), 7);
  Rng rng(8);
  PackNetMasks masks;
  for (int s = 0; s < 2; ++s) packnet_stage(l, masks, random_samples(40, rng), s, 0.5);
  PackNetMasks back;
  back.load_state(masks.save_state(), "test");
  for (int k = 0; k < masks.num_layers(); ++k) CHECK(back.owner(k) == masks.owner(k));
  CHECK(back.policy_masks().task_owner_limit == masks.policy_masks().task_owner_limit);
  // a stage of no task of its own (BB10's buckets, --packnet-eval whole): every task acts with it all
  back.finish_stage(2, -1, 10);
  CHECK(back.policy_masks().task_owner_limit == std::vector<int>(10, 2));
  std::vector<ModelState> bad = masks.save_state();
  bad[0].params[1].data[3] = 2.5f;
  CHECK_THROWS_WITH(back.load_state(bad, "ck"), doctest::Contains("ck: packnet/owner"));

  const PolicyMasks pm = masks.policy_masks();
  auto load_error = [&](const MlpView& v, const std::vector<int>& limits) {
    test::AlignedBytes f(policy_file_bytes(v, test::test_provenance(), limits));
    PolicyModel m;
    const Status s = load_policy(f.data(), f.size, &m);
    CHECK(!s.ok());
    return std::string(s.what());
  };
  MlpView v = with_masks(l.view(), pm);
  // an unowned weight that is not zero: the mask and the weights disagree
  std::vector<float> w0(v.layers[0].weight, v.layers[0].weight + v.layers[0].in * v.layers[0].out);
  const auto* own0 = v.layers[0].owner;
  const size_t unowned = static_cast<size_t>(std::find(own0, own0 + w0.size(), kUnownedWeight) - own0);
  REQUIRE(unowned < w0.size());
  w0[unowned] = 0.5f;
  MlpView broken = v;
  broken.layers[0].weight = w0.data();
  CHECK(load_error(broken, pm.task_owner_limit).find("owned by no stage (owner 255) but not 0") !=
        std::string::npos);
  // an owner above every task's limit
  std::vector<int> low(10, 0);
  CHECK(load_error(v, low).find("above every task's limit") != std::string::npos);
  // masks on some layers only
  MlpView partial = v;
  partial.layers[1].owner = nullptr;
  CHECK(load_error(partial, pm.task_owner_limit).find("layers[1].owner: missing") != std::string::npos);
  // masks without the tasks' limits, and limits without masks
  CHECK(load_error(l.view(), pm.task_owner_limit).find("task_owner_limit: given, but the layers") !=
        std::string::npos);
  // masks written as a file of the version before them (an old runtime would run them unmasked)
  CHECK(load_error(v, {}).find("layers[0].owner: an ownership mask needs schema_version 2") !=
        std::string::npos);
  std::vector<int> short_limits(pm.task_owner_limit.begin(), pm.task_owner_limit.begin() + 4);
  CHECK(load_error(v, short_limits).find("task_owner_limit: expected 10 entries") != std::string::npos);
}
