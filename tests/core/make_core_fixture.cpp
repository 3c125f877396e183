// Writes the runtime core's fixture (tests/core/core_cases.hpp) on the host, from real code: a learner
// (trainer/learner.hpp, 49 -> 64 x 2 -> 4) trained for 400 Adam steps on a fixed synthetic task, exported
// by the trainer's policy writer, and its actions on 40 seeded observations computed by the runtime core.
// The cross builds and the heap-free harness check their outputs against these.
//   build/ci/tests/tdgr_make_core_fixture tests/core/fixtures       (what made the committed files)
//   build/ci/tests/tdgr_make_core_fixture --int8 tests/core/fixtures
//       the int8 fixture: policy_int8.tdgrp, the committed policy.tdgrp's weights quantised by the
//       trainer's export (trainer/quantize.hpp), and cases_int8.bin, its actions on cases.bin's
//       observations. An int8 forward is exact integer sums and one fixed float order, so every target
//       must reproduce these actions bit for bit.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/core_cases.hpp"
#include "tdgr/policy_inference.hpp"
#include "tdgr/rng.hpp"
#include "trainer/export.hpp"
#include "trainer/learner.hpp"

namespace {

constexpr int kObs = 39, kTasks = 10, kActions = 4;

// A smooth target the learner can fit partly: each action a tanh of a few observations and the task.
void target(const float* obs, int task, float* a) {
  for (int k = 0; k < kActions; ++k)
    a[k] = 0.8f * std::tanh(2.0f * (obs[3 * k] - obs[3 * k + 1]) + 0.3f * (task - 4.5f) / 4.5f);
}

bool write(const std::string& path, const void* data, std::size_t n) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, n, f) == n;
  return std::fclose(f) == 0 && ok;
}

void put_u32(std::string& s, std::uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); }
void put_floats(std::string& s, const float* v, int n) {
  s.append(reinterpret_cast<const char*>(v), 4 * static_cast<std::size_t>(n));
}

// The provenance the fixture policies carry.
tdgr::PolicyProvenance fixture_provenance(const char* preset) {
  tdgr::PolicyProvenance p;
  p.run_dir = "tests/core/fixtures";
  p.benchmark = "cw10";
  p.method = "finetune";
  p.preset = preset;
  p.run_seed = 1;
  p.stage = 1;
  p.stage_name = "synthetic";
  return p;
}

// A policy file loaded, planned and initialised by the runtime core, as a target would.
struct CoreInference {
  std::vector<std::uint64_t> aligned;  // the file, 8-byte aligned
  tdgr::PolicyModel model;
  tdgr::InferencePlan plan;
  tdgr::PolicyInference inference;
  bool ready(const std::string& policy) {
    aligned.assign(policy.size() / 8 + 1, 0);
    std::memcpy(aligned.data(), policy.data(), policy.size());
    tdgr::Status s = tdgr::load_policy(aligned.data(), policy.size(), &model);
    if (s) s = tdgr::plan_policy_inference(model, &plan);
    alignas(64) static unsigned char arena[1 << 16];
    if (s) s = inference.init(model, arena, sizeof arena);
    if (!s) std::fprintf(stderr, "tdgr_make_core_fixture: %s\n", s.what());
    return s.ok();
  }
};

// cases.bin's header: magic, version, counts and the arena the core planned.
std::string cases_header(std::uint32_t count, std::uint32_t obs_dim, std::uint32_t action_dim,
                         std::size_t arena_bytes) {
  std::string out("TDGC", 4);
  put_u32(out, 1);
  put_u32(out, count);
  put_u32(out, obs_dim);
  put_u32(out, action_dim);
  put_u32(out, static_cast<std::uint32_t>(arena_bytes));
  return out;
}

bool read_all(const std::string& path, std::vector<std::uint64_t>* words, std::size_t* size) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  std::string bytes;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) bytes.append(buf, n);
  std::fclose(f);
  words->assign(bytes.size() / 8 + 1, 0);
  std::memcpy(words->data(), bytes.data(), bytes.size());
  *size = bytes.size();
  return true;
}

int make_int8_fixture(const std::string& dir) {
  std::vector<std::uint64_t> policy_words, case_words;
  std::size_t policy_size = 0, cases_size = 0;
  if (!read_all(dir + "/policy.tdgrp", &policy_words, &policy_size) ||
      !read_all(dir + "/cases.bin", &case_words, &cases_size)) {
    std::fprintf(stderr, "tdgr_make_core_fixture: cannot read %s/policy.tdgrp and cases.bin\n", dir.c_str());
    return 1;
  }
  tdgr::PolicyModel float_model;
  tdgr::Status s = tdgr::load_policy(policy_words.data(), policy_size, &float_model);
  tdgr::test::CoreCases cases;
  if (!s || !tdgr::test::parse_core_cases(case_words.data(), cases_size, &cases)) {
    std::fprintf(stderr, "tdgr_make_core_fixture: %s\n", s ? "cases.bin does not parse" : s.what());
    return 1;
  }
  const std::string policy =
      tdgr::policy_file_bytes(float_model.mlp, fixture_provenance("core-fixture-int8"), {}, true);
  CoreInference core;
  if (!core.ready(policy)) return 1;
  std::string out = cases_header(cases.count, cases.obs_dim, cases.action_dim, core.plan.arena_bytes);
  double max_diff = 0;
  for (std::uint32_t c = 0; c < cases.count; ++c) {
    float obs[kObs], action[kActions], float_action[kActions];
    cases.obs(c, obs);
    cases.action(c, float_action);
    if (!core.inference.act(static_cast<int>(cases.task(c)), obs, action)) return 1;
    for (int k = 0; k < kActions; ++k)
      max_diff = std::max(max_diff, static_cast<double>(std::fabs(action[k] - float_action[k])));
    put_u32(out, cases.task(c));
    put_floats(out, obs, kObs);
    put_floats(out, action, kActions);
  }
  if (!write(dir + "/policy_int8.tdgrp", policy.data(), policy.size()) ||
      !write(dir + "/cases_int8.bin", out.data(), out.size())) {
    std::fprintf(stderr, "tdgr_make_core_fixture: cannot write into %s\n", dir.c_str());
    return 1;
  }
  std::printf(
      "%s/policy_int8.tdgrp: %zu bytes (float: %zu); cases_int8.bin: %u cases, arena %zu bytes, "
      "max |int8 - float| %.4g\n",
      dir.c_str(), policy.size(), policy_size, cases.count, core.plan.arena_bytes, max_diff);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--int8") == 0) return make_int8_fixture(argv[2]);
  if (argc != 2) {
    std::fprintf(stderr, "usage: tdgr_make_core_fixture [--int8] OUT_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  tdgr::LearnerConfig cfg;
  cfg.hidden = {64, 64};
  cfg.lr = 1e-3;
  tdgr::Learner learner(cfg, 20240);
  tdgr::Rng rng(tdgr::derive_seed(1, "core-fixture/train"));
  const int batch = 32;
  tdgr::nn::Matrix<float> x(batch, kObs + kTasks), y(batch, kActions);
  float loss = 0;
  for (int step = 0; step < 400; ++step) {
    x.setZero();
    for (int r = 0; r < batch; ++r) {
      for (int i = 0; i < kObs; ++i) x(r, i) = static_cast<float>(rng.uniform(-1.0, 1.0));
      const int task = static_cast<int>(rng.next_u64() % kTasks);
      x(r, kObs + task) = 1.0f;
      target(&x(r, 0), task, &y(r, 0));
    }
    loss = learner.train_step(x, y);
  }

  const std::string policy = tdgr::policy_file_bytes(learner.view(), fixture_provenance("core-fixture"));
  CoreInference core;
  if (!core.ready(policy)) return 1;

  const int count = 40;
  std::string cases = cases_header(count, kObs, kActions, core.plan.arena_bytes);
  tdgr::Rng case_rng(tdgr::derive_seed(1, "core-fixture/cases"));
  int clipped = 0;
  for (int c = 0; c < count; ++c) {
    float obs[kObs], action[kActions];
    for (float& o : obs) o = static_cast<float>(case_rng.uniform(-1.0, 1.0));
    const int task = c % kTasks;
    if (!core.inference.act(task, obs, action)) {
      std::fprintf(stderr, "tdgr_make_core_fixture: non-finite action in case %d\n", c);
      return 1;
    }
    for (float a : action) clipped += std::fabs(a) >= 1.0f;
    put_u32(cases, static_cast<std::uint32_t>(task));
    put_floats(cases, obs, kObs);
    put_floats(cases, action, kActions);
  }
  if (!write(dir + "/policy.tdgrp", policy.data(), policy.size()) ||
      !write(dir + "/cases.bin", cases.data(), cases.size())) {
    std::fprintf(stderr, "tdgr_make_core_fixture: cannot write into %s\n", dir.c_str());
    return 1;
  }
  std::printf("%s/policy.tdgrp: %zu bytes, %lld parameters, final training loss %.4f\n", dir.c_str(),
              policy.size(), core.model.num_params, loss);
  std::printf("%s/cases.bin: %d cases (%d of %d actions at the clip), arena %zu bytes\n", dir.c_str(), count,
              clipped, count * kActions, core.plan.arena_bytes);
  return 0;
}
