// The runtime core's tests in a program with no heap (heapfree_trap.cpp): with the trap armed for the
// whole of main, a real policy (tests/core/fixtures, linked in as bytes) is verified, planned, bound to an
// arena in static storage and run on the fixture's inputs, whose outputs must match the host's within
// 1e-6; the verifier's error paths (their messages too) run as well. Any allocation or release ends the
// program with "heapfree: TRAP: <function> ...". A hand-written harness, since a test framework allocates.
//   tdgr_heapfree_tests                      the tests (exit 0 when all pass)
//   tdgr_heapfree_tests --positive-control   calls operator new while armed: must trap (the trap works)
#include <unistd.h>

#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "core/core_cases.hpp"
#include "heapfree/heapfree_fixture.hpp"
#include "heapfree/heapfree_trap.hpp"
#include "tdgr/generator_file.hpp"
#include "tdgr/policy_inference.hpp"
#include "tdgr/policy_model.hpp"

namespace {

using namespace tdgr;

int g_checks = 0, g_failures = 0;

// printf to stdout through a static buffer and write(2): stdio's own buffer would come from the heap.
void say(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void say(const char* fmt, ...) {
  static char line[512];
  va_list args;
  va_start(args, fmt);
  const int n = std::vsnprintf(line, sizeof line, fmt, args);
  va_end(args);
  std::size_t left = n < 0                                       ? 0
                     : static_cast<std::size_t>(n) < sizeof line ? static_cast<std::size_t>(n)
                                                                 : sizeof line - 1;
  const char* p = line;
  while (left > 0) {
    const ssize_t w = ::write(1, p, left);
    if (w <= 0) return;
    p += w;
    left -= static_cast<std::size_t>(w);
  }
}

#define HF_CHECK(cond)                                             \
  do {                                                             \
    ++g_checks;                                                    \
    if (!(cond)) {                                                 \
      ++g_failures;                                                \
      say("%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                              \
  } while (0)

// A message check: the status failed and its text contains `part`.
bool fails_with(const Status& s, const char* part) {
  if (s.ok()) return false;
  if (std::strstr(s.what(), part)) return true;
  say("  unexpected message: \"%s\" (expected \"%s\")\n", s.what(), part);
  return false;
}

// Static storage only: room for the fixture policy's copy and its arena.
alignas(64) unsigned char g_model_copy[1 << 17];
alignas(64) unsigned char g_arena[1 << 16];

struct Fixture {
  PolicyModel model;
  test::CoreCases cases;
};

void test_load_and_plan(Fixture& f) {
  const heapfree::Blob policy = heapfree::fixture_policy();
  const heapfree::Blob cases = heapfree::fixture_cases();
  HF_CHECK(test::parse_core_cases(cases.data, cases.size, &f.cases));
  HF_CHECK(reinterpret_cast<std::uintptr_t>(policy.data) % 64 == 0);
  const Status s = load_policy(policy.data, policy.size, &f.model);
  if (!s) say("  load_policy: %s\n", s.what());
  HF_CHECK(s.ok());
  HF_CHECK(f.model.obs_dim == static_cast<int>(f.cases.obs_dim));
  HF_CHECK(f.model.action_dim == static_cast<int>(f.cases.action_dim));
  HF_CHECK(f.model.num_tasks == 10);
  HF_CHECK(f.model.task_index("push-v2") == 6);
  HF_CHECK(std::strncmp(f.model.producer(), "tdgr ", 5) == 0);

  InferencePlan plan;
  HF_CHECK(plan_policy_inference(f.model, &plan).ok());
  HF_CHECK(plan.arena_bytes == f.cases.arena_bytes);  // the host's plan holds here
  HF_CHECK(plan.arena_alignment == 64);
  HF_CHECK(plan.model_bytes == policy.size);
  HF_CHECK(plan.num_parts == 3);
  HF_CHECK(plan.arena_bytes <= sizeof g_arena);
  say("  policy %zu bytes, %lld parameters; plan: arena %zu bytes aligned to %zu (host's plan: %u)\n",
      policy.size, f.model.num_params, plan.arena_bytes, plan.arena_alignment, f.cases.arena_bytes);
}

void test_inference(const Fixture& f) {
  InferencePlan plan;
  HF_CHECK(plan_policy_inference(f.model, &plan).ok());
  PolicyInference inference;
  HF_CHECK(fails_with(inference.init(f.model, g_arena, plan.arena_bytes - 1), "this policy needs"));
  HF_CHECK(fails_with(inference.init(f.model, g_arena + 8, plan.arena_bytes), "aligned"));
  const Status s = inference.init(f.model, g_arena, plan.arena_bytes);
  HF_CHECK(s.ok());
  HF_CHECK(inference.arena().high_water() == plan.arena_bytes);

  float obs[64], expected[16], action[16];
  double max_diff = 0;
  int identical = 0, inside = 0;
  for (std::uint32_t c = 0; c < f.cases.count; ++c) {
    f.cases.obs(c, obs);
    f.cases.action(c, expected);
    HF_CHECK(inference.act(static_cast<int>(f.cases.task(c)), obs, action));
    bool same = true;
    for (std::uint32_t k = 0; k < f.cases.action_dim; ++k) {
      max_diff = std::fmax(max_diff, std::fabs(static_cast<double>(action[k]) - expected[k]));
      same = same && std::memcmp(&action[k], &expected[k], sizeof(float)) == 0;
      inside += std::fabs(expected[k]) < 1.0f;
    }
    identical += same;
  }
  HF_CHECK(max_diff <= 1e-6);
  HF_CHECK(inside * 2 >= static_cast<int>(f.cases.count * f.cases.action_dim));  // not all at the clip
  HF_CHECK(!inference.act(-1, obs, action));
  HF_CHECK(!inference.act(f.model.num_tasks, obs, action));
  say("  %u cases: max |host - here| = %.3g (%d of %u bit-identical)\n", f.cases.count, max_diff, identical,
      f.cases.count);

  // The steady state: many steps, same arena, no other memory.
  f.cases.obs(0, obs);
  float sum = 0;
  for (int step = 0; step < 10000; ++step) {
    obs[step % f.cases.obs_dim] += 1e-3f;
    HF_CHECK(inference.act(step % f.model.num_tasks, obs, action));
    sum += action[0];
  }
  HF_CHECK(std::isfinite(sum));
}

// A non-finite output is reported before clipping: the last layer's first row at the largest float
// (finite, so the file verifies) overflows to +inf on any positive hidden unit.
void test_non_finite_output(const Fixture& f) {
  const heapfree::Blob policy = heapfree::fixture_policy();
  std::memcpy(g_model_copy, policy.data, policy.size);
  const DenseLayerView& last = f.model.mlp.layers[f.model.mlp.num_layers - 1];
  const std::size_t at =
      static_cast<std::size_t>(reinterpret_cast<const unsigned char*>(last.weight) - policy.data);
  const float big = 3.40282347e38f;
  for (int i = 0; i < last.in; ++i) std::memcpy(g_model_copy + at + 4 * static_cast<std::size_t>(i), &big, 4);
  PolicyModel m;
  HF_CHECK(load_policy(g_model_copy, policy.size, &m).ok());
  PolicyInference inference;
  InferencePlan plan;
  HF_CHECK(plan_policy_inference(m, &plan).ok());
  HF_CHECK(inference.init(m, g_arena, plan.arena_bytes).ok());
  float obs[64], action[16];
  for (float& o : obs) o = 0.5f;
  HF_CHECK(!inference.act(0, obs, action));
  HF_CHECK(action[0] == 1.0f);
}

void test_verification_errors(const Fixture& f) {
  const heapfree::Blob policy = heapfree::fixture_policy();
  HF_CHECK(policy.size <= sizeof g_model_copy);
  PolicyModel m;
  HF_CHECK(fails_with(load_policy(policy.data, 0, &m), "empty"));
  HF_CHECK(fails_with(load_policy(policy.data, policy.size - 8, &m), "truncated"));
  std::memcpy(g_model_copy, policy.data, policy.size);
  HF_CHECK(fails_with(load_policy(g_model_copy + 4, policy.size, &m), "8-byte aligned"));
  g_model_copy[8] ^= 0x20;  // the identifier "TDGP" -> "tDGP"
  HF_CHECK(fails_with(load_policy(g_model_copy, policy.size, &m), "not a tdgr policy"));
  g_model_copy[8] ^= 0x20;
  HF_CHECK(load_policy(g_model_copy, policy.size, &m).ok());
  // A non-finite weight, found by its offset in the buffer.
  const std::size_t at =
      static_cast<std::size_t>(reinterpret_cast<const unsigned char*>(f.model.mlp.layers[1].weight) -
                               policy.data) +
      4 * 5;
  const float nan = std::nanf("");
  std::memcpy(g_model_copy + at, &nan, 4);
  HF_CHECK(
      fails_with(load_policy(g_model_copy, policy.size, &m), "layers[1].weight[5]: not a finite number"));
  HF_CHECK(!m.root);
  // The generator verifier refuses a policy file.
  GeneratorInfo g;
  HF_CHECK(fails_with(load_generator(policy.data, policy.size, &g), "generator"));
}

[[noreturn]] void positive_control() {
  heapfree::arm();
  say("heapfree: positive control: operator new while armed (this must trap)\n");
  void* (*volatile allocate)(std::size_t) = &::operator new;
  void* volatile p = allocate(16);
  (void)p;
  heapfree::disarm();
  say("heapfree: positive control FAILED: operator new returned\n");
  _exit(1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--positive-control") == 0) positive_control();
  if (argc != 1) {
    say("usage: tdgr_heapfree_tests [--positive-control]\n");
    return 2;
  }
  const unsigned long refused = heapfree::refused_before_arming();
  heapfree::arm();
  say("heapfree: armed (malloc, free, operator new and delete trap from here on)\n");
  Fixture f;
  test_load_and_plan(f);
  if (g_failures == 0) {
    test_inference(f);
    test_non_finite_output(f);
    test_verification_errors(f);
  }
  heapfree::disarm();
  say("heapfree: %d checks, %d failed, no allocation; before main the start-up asked for %lu block(s), "
      "refused (this program has no heap)\n",
      g_checks, g_failures, refused);
  return g_failures == 0 ? 0 : 1;
}
