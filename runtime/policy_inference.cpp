#include "tdgr/policy_inference.hpp"

#include <algorithm>
#include <cmath>

namespace tdgr {

#if defined(TDGR_HEAPFREE_SELFTEST_ALLOC)
// The heap-free check's negative control (tests/heapfree, library tdgr_runtime_core_selftest_alloc only):
// one deliberate allocation a step, through a volatile pointer so that the compiler cannot remove it.
namespace {
float* volatile heapfree_selftest_sink = nullptr;
}
#endif

PolicyBuffers lay_out_policy_buffers(Arena& a, const PolicyModel& m) {
  PolicyBuffers b;
  b.input =
      a.allocate_array<float>(static_cast<std::size_t>(m.input_dim()), "activations: input", kArenaAlignment);
  b.scratch = a.allocate_array<float>(m.mlp.scratch_floats(), "activations: hidden", kArenaAlignment);
  b.output =
      a.allocate_array<float>(static_cast<std::size_t>(m.action_dim), "activations: output", kArenaAlignment);
  return b;
}

bool policy_step(const PolicyModel& m, int task_index, const PolicyBuffers& b, float* action,
                 bool* saturated) {
#if defined(TDGR_HEAPFREE_SELFTEST_ALLOC)
  heapfree_selftest_sink = new float[static_cast<std::size_t>(m.input_dim())];
  delete[] heapfree_selftest_sink;
#endif
  float* input = b.input;
  const int n = m.input_dim();
  for (int i = m.obs_dim; i < n; ++i) input[i] = 0.0f;
  input[m.onehot_offset + task_index] = 1.0f;
  if (m.input_scale)
    for (int i = 0; i < n; ++i) input[i] = input[i] * m.input_scale[i] + m.input_offset[i];
  mlp_forward(m.mlp, input, b.output, b.scratch, m.owner_limit(task_index));
  bool finite = true, clipped = false;
  for (int i = 0; i < m.action_dim; ++i) {
    float y = b.output[i];
    if (m.output_scale) y = y * m.output_scale[i] + m.output_offset[i];
    finite = finite && std::isfinite(y);  // before clipping, which would hide an infinity
    if (m.action_low) {
      clipped = clipped || y < m.action_low[i] || y > m.action_high[i];
      y = std::min(std::max(y, m.action_low[i]), m.action_high[i]);
    }
    action[i] = y;
  }
  if (saturated) *saturated = clipped;
  return finite;
}

Status plan_policy_inference(const PolicyModel& model, InferencePlan* plan) {
  *plan = InferencePlan{};
  if (!model.root) return Status::error(StatusCode::invalid_argument, "no policy loaded");
  Arena a = Arena::planning();
  lay_out_policy_buffers(a, model);
  plan->arena_bytes = a.high_water();
  plan->model_bytes = model.file_bytes;
  plan->num_parts = a.record_count();
  for (int i = 0; i < a.record_count(); ++i) plan->parts[i] = a.record(i);
  return Status::success();
}

Status PolicyInference::init(const PolicyModel& model, void* arena, std::size_t bytes) {
  *this = PolicyInference{};
  if (!model.root) return Status::error(StatusCode::invalid_argument, "no policy loaded");
  Arena a(arena, bytes);
  if (!a.valid())
    return Status::error(StatusCode::invalid_argument, "the arena must be %zu-byte aligned", kArenaAlignment);
  const PolicyBuffers b = lay_out_policy_buffers(a, model);
  if (a.failed()) {
    Arena p = Arena::planning();
    lay_out_policy_buffers(p, model);
    return Status::error(StatusCode::invalid_argument, "the arena holds %zu bytes; this policy needs %zu",
                         bytes, p.high_water());
  }
  model_ = &model;
  arena_ = a;
  buffers_ = b;
  return Status::success();
}

bool PolicyInference::act(int task_index, const float* obs, float* action) {
  if (!model_ || task_index < 0 || task_index >= model_->num_tasks) return false;
  for (int i = 0; i < model_->obs_dim; ++i) buffers_.input[i] = obs[i];
  return policy_step(*model_, task_index, buffers_, action);
}

}  // namespace tdgr
