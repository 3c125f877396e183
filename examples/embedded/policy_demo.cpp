#include "policy_demo.hpp"

#include <tdgr/checksum.hpp>
#include <tdgr/policy_inference.hpp>
#include <tdgr/policy_model.hpp>
#include <tdgr/rng.hpp>
#include <tdgr/text_format.hpp>

#include <cstdint>
#include <cstring>

#include "tdgr_policy.h"  // generated: the model's words and every size below

namespace {

// Everything the loop keeps, reserved statically: no heap, no file system. The sizes come from the
// generated header; the plan is checked against them at start-up.
alignas(TDGR_POLICY_ARENA_ALIGNMENT) unsigned char arena[TDGR_POLICY_ARENA_BYTES];
tdgr::PolicyModel model;
tdgr::PolicyInference policy;
float observation[TDGR_POLICY_OBS_DIM];
float action[TDGR_POLICY_ACTION_DIM];

std::uint32_t bits(float x) {
  std::uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

int fail(WriteLine write, const char* what, const char* detail) {
  char line[320];
  tdgr::format_text(line, sizeof line, "error: %s: %s", what, detail);
  write(line);
  return 1;
}

}  // namespace

int run_policy_demo(WriteLine write, int steps) {
  tdgr::Status s = tdgr::load_policy(TDGR_POLICY_MODEL_DATA, TDGR_POLICY_MODEL_BYTES, &model);
  if (!s) return fail(write, "load_policy", s.what());
  tdgr::InferencePlan plan;
  s = tdgr::plan_policy_inference(model, &plan);
  if (!s) return fail(write, "plan_policy_inference", s.what());
  if (plan.arena_bytes != TDGR_POLICY_ARENA_BYTES || model.obs_dim != TDGR_POLICY_OBS_DIM ||
      model.action_dim != TDGR_POLICY_ACTION_DIM)
    return fail(write, "tdgr_policy.h", "its sizes are not this model's (embed it again)");
  s = policy.init(model, arena, sizeof arena);
  if (!s) return fail(write, "PolicyInference::init", s.what());
  char line[320];
  tdgr::format_text(line, sizeof line,
                    "policy %s: %d -> %d, %d tasks, model %u bytes in flash, arena %u bytes",
                    model.producer(), model.obs_dim, model.action_dim, model.num_tasks,
                    static_cast<unsigned>(TDGR_POLICY_MODEL_BYTES), static_cast<unsigned>(sizeof arena));
  write(line);

  // The stand-in plant: a hand at observation[0..2] that moves by the action, a gripper reading at [3]
  // that follows it; the rest of the observation stays as drawn. Each task in turn for steps / tasks.
  tdgr::Rng rng(tdgr::derive_seed(1, "embedded-demo"));
  for (float& x : observation) x = static_cast<float>(rng.uniform(-0.5, 0.5));
  std::uint32_t crc = 0;
  const int per_task = steps / model.num_tasks > 0 ? steps / model.num_tasks : 1;
  for (int t = 0; t < steps; ++t) {
    const int task = (t / per_task) % model.num_tasks;
    if (!policy.act(task, observation, action)) return fail(write, "act", "a non-finite action");
    for (int i = 0; i < 3 && i < model.obs_dim && i < model.action_dim; ++i)
      observation[i] += 0.01f * action[i];
    if (model.obs_dim > 3 && model.action_dim > 3) observation[3] = 0.5f * (action[3] + 1.0f);
    crc = tdgr::crc32c(action, sizeof action, crc);
    std::size_t n = tdgr::format_text(line, sizeof line, "step %d task %d:", t, task);
    for (float a : action)
      n += tdgr::format_text(line + n, sizeof line - n, " %08x", static_cast<unsigned>(bits(a)));
    write(line);
  }
  tdgr::format_text(line, sizeof line, "%d steps, crc32c of the actions %08x", steps,
                    static_cast<unsigned>(crc));
  write(line);
  return 0;
}
