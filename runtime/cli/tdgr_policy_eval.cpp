// tdgr-policy-eval: a policy's actions on seeded inputs, printed exactly (%.9g round-trips a float), so
// that two targets can be compared on the same inputs (scripts/cross.sh compare: the host against
// aarch64 under qemu). Runs the runtime core alone: no MuJoCo, no simulator.
//   tdgr-policy-eval MODEL [CASES] [SEED]     CASES observations (default 100), uniform in [-1, 1) from
//                                             SEED (default 1); case c runs task c % tasks
// Prints the plan first ("plan: arena N bytes, aligned to A; model M bytes, aligned to B"), then one line
// a case: "TASK a0 a1 ..." (task index, then the action).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "tdgr/model_file.hpp"
#include "tdgr/policy_inference.hpp"
#include "tdgr/rng.hpp"

namespace {

int fail(const char* what) {
  std::fprintf(stderr, "tdgr-policy-eval: error: %s\n", what);
  return 1;
}

bool parse_count(const char* s, unsigned long long max, unsigned long long* out) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s, &end, 10);
  if (!*s || *end || v > max) return false;
  *out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4 || std::strcmp(argv[1], "--help") == 0) {
    std::fprintf(stderr, "usage: tdgr-policy-eval MODEL [CASES] [SEED]\n");
    return argc == 2 ? 0 : 2;
  }
  unsigned long long cases = 100, seed = 1;
  if (argc > 2 && !parse_count(argv[2], 10000000, &cases)) return fail("CASES: expected 0 .. 10000000");
  if (argc > 3 && !parse_count(argv[3], ~0ull, &seed)) return fail("SEED: expected an unsigned integer");

  std::size_t size = 0;
  tdgr::Status s = tdgr::file_size(argv[1], &size);
  if (!s) return fail(s.what());
  std::vector<std::uint64_t> file((size + 7) / 8);  // 8-byte aligned
  s = tdgr::read_file_into(argv[1], file.data(), file.size() * 8, &size);
  if (!s) return fail(s.what());
  tdgr::PolicyModel model;
  s = tdgr::load_policy(file.data(), size, &model);
  if (!s) {
    std::fprintf(stderr, "tdgr-policy-eval: error: %s: %s\n", argv[1], s.what());
    return 1;
  }
  tdgr::InferencePlan plan;
  s = tdgr::plan_policy_inference(model, &plan);
  if (!s) return fail(s.what());
  std::printf("plan: arena %zu bytes, aligned to %zu; model %zu bytes, aligned to %zu\n", plan.arena_bytes,
              plan.arena_alignment, plan.model_bytes, plan.model_alignment);
  std::vector<std::uint64_t> arena_words(plan.arena_bytes / 8 + tdgr::kArenaAlignment / 8 + 1);
  auto* base = reinterpret_cast<unsigned char*>(arena_words.data());
  base += (tdgr::kArenaAlignment - reinterpret_cast<std::uintptr_t>(base) % tdgr::kArenaAlignment) %
          tdgr::kArenaAlignment;
  tdgr::PolicyInference policy;
  s = policy.init(model, base, plan.arena_bytes);
  if (!s) return fail(s.what());

  tdgr::Rng rng(tdgr::derive_seed(seed, "policy-eval"));
  std::vector<float> obs(static_cast<std::size_t>(model.obs_dim));
  std::vector<float> action(static_cast<std::size_t>(model.action_dim));
  for (unsigned long long c = 0; c < cases; ++c) {
    for (float& x : obs) x = static_cast<float>(rng.uniform(-1.0, 1.0));
    const int task = static_cast<int>(c % static_cast<unsigned long long>(model.num_tasks));
    const bool finite = policy.act(task, obs.data(), action.data());
    std::printf("%d", task);
    for (float a : action) std::printf(" %.9g", a);
    std::printf("%s\n", finite ? "" : " non-finite");
  }
  return 0;
}
