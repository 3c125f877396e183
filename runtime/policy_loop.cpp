#include "tdgr/policy_loop.hpp"

#include <mujoco/mjxmacro.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string_view>
#include <thread>

#include "tdgr/rng.hpp"

namespace tdgr {

namespace {

using Clock = std::chrono::steady_clock;

std::uint32_t elapsed_ns(Clock::time_point a, Clock::time_point b) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(b - a).count();
  return ns <= 0 ? 0u : ns >= 0xFFFFFFFFll ? 0xFFFFFFFFu : static_cast<std::uint32_t>(ns);
}

struct Layout {
  std::uint32_t* policy_ns = nullptr;
  std::uint32_t* step_ns = nullptr;
  PolicyBuffers activations;
};

// The one layout of the arena, run by plan_policy_run on a planning arena and by init on the real one.
// The latency rings come first and the activations (the runtime core's layout) last, so the bytes written
// every step end at the arena's high-water mark (the memory test measures what is really touched).
Layout lay_out(Arena& a, const PolicyModel& m, const LoopOptions& opt) {
  Layout l;
  l.policy_ns = a.allocate_array<std::uint32_t>(opt.latency_capacity, "latency: policy", kArenaAlignment);
  l.step_ns = a.allocate_array<std::uint32_t>(opt.latency_capacity, "latency: step", kArenaAlignment);
  l.activations = lay_out_policy_buffers(a, m);
  return l;
}

Status check_compatible(const PolicyModel& m, const LoopOptions& opt) {
  if (!m.root) return Status::error(StatusCode::invalid_argument, "no policy loaded");
  if (m.obs_dim != kObsDim || m.action_dim != kActionDim)
    return Status::error(StatusCode::invalid_model,
                         "the policy maps %d observations to %d actions; the CW10 tasks need %d -> %d",
                         m.obs_dim, m.action_dim, kObsDim, kActionDim);
  if (opt.max_steps < 1) return Status::error(StatusCode::invalid_argument, "max_steps must be positive");
  if (opt.latency_capacity < 1 || opt.latency_capacity > (std::size_t(1) << 28))
    return Status::error(StatusCode::invalid_argument, "latency_capacity must be 1 .. 2^28");
  return Status::success();
}

}  // namespace

std::uint64_t policy_episode_seed(std::uint64_t seed, const char* task, int episode) {
  const std::uint64_t task_seed = derive_seed(derive_seed(seed, "eval"), std::string_view(task));
  return derive_seed(task_seed, static_cast<std::uint64_t>(episode));
}

double control_period_s(const mjModel* m) { return kSubsteps * m->opt.timestep; }

MujocoMemory mujoco_memory(const mjModel* m) {
  MujocoMemory mem;
  mem.model_bytes = sizeof(mjModel) + static_cast<std::size_t>(m->nbuffer);
  // mj_makeData: every pointer field of mjData in one buffer, each starting at a multiple of 64 bytes.
  std::size_t buffer = 0;
  auto add = [&buffer](std::size_t bytes) { buffer = (buffer + 63) / 64 * 64 + bytes; };
  const int nv = m->nv, njmax = m->njmax;  // what MJDATA_POINTERS_PREAMBLE(m) declares
  // clang-format off
#define X(type, name, nr, nc) add(sizeof(type) * static_cast<std::size_t>(m->nr) * static_cast<std::size_t>(nc));
  MJDATA_POINTERS
#undef X
  // clang-format on
  mem.data_buffer_bytes = buffer;
  mem.stack_bytes = static_cast<std::size_t>(m->nstack) * sizeof(mjtNum);
  mem.data_bytes = sizeof(mjData) + mem.data_buffer_bytes + mem.stack_bytes;
  return mem;
}

Status plan_policy_run(const PolicyModel& model, const mjModel* scene, const LoopOptions& opt,
                       RunPlan* plan) {
  *plan = RunPlan{};
  Status s = check_compatible(model, opt);
  if (!s) return s;
  Arena a = Arena::planning();
  lay_out(a, model, opt);
  plan->arena_bytes = a.high_water();
  plan->num_parts = a.record_count();
  for (int i = 0; i < a.record_count(); ++i) plan->parts[i] = a.record(i);
  plan->model_file_bytes = model.file_bytes;
  if (scene) plan->mujoco = mujoco_memory(scene);
  plan->loop_object_bytes = sizeof(PolicyLoop);
  return Status::success();
}

Status PolicyLoop::init(const PolicyModel& model, Task& task, const LoopOptions& opt, void* arena,
                        std::size_t bytes) {
  Status s = check_compatible(model, opt);
  if (!s) return s;
  const int index = model.task_index(task.info().name);
  if (index < 0)
    return Status::error(StatusCode::invalid_argument, "the policy was not trained on task '%s'",
                         task.info().name);
  Arena a(arena, bytes);
  if (!a.valid())
    return Status::error(StatusCode::invalid_argument, "the arena must be %zu-byte aligned", kArenaAlignment);
  const Layout l = lay_out(a, model, opt);
  if (a.failed()) {
    Arena p = Arena::planning();
    lay_out(p, model, opt);
    return Status::error(StatusCode::invalid_argument, "the arena holds %zu bytes; this policy needs %zu",
                         bytes, p.high_water());
  }
  model_ = &model;
  task_ = &task;
  opt_ = opt;
  arena_ = a;
  onehot_index_ = index;
  deadline_s_ = opt.deadline_s > 0 ? opt.deadline_s : control_period_s(task.model());
  deadline_ns_ = static_cast<std::uint32_t>(std::min(4.0e9, deadline_s_ * 1e9));
  period_ns_ = static_cast<std::int64_t>(control_period_s(task.model()) * 1e9);
  spin_ns_ = static_cast<std::int64_t>(opt.spin_s > 0 ? std::min(opt.spin_s, 1.0) * 1e9 : 0);
  buffers_ = l.activations;
  policy_ = Series{};
  step_ = Series{};
  policy_.samples = l.policy_ns;
  step_.samples = l.step_ns;
  faults_ = FaultCounts{};
  for (double& x : safe_action_) x = 0;
  return Status::success();
}

void PolicyLoop::reset_stats() {
  policy_.count = policy_.misses = step_.count = step_.misses = 0;
  policy_.max_ns = step_.max_ns = 0;
  policy_.sum_ns = step_.sum_ns = 0;
  faults_ = FaultCounts{};
}

void PolicyLoop::record(Series& s, std::uint32_t ns, bool count_miss) {
  s.samples[static_cast<std::size_t>(s.count) % opt_.latency_capacity] = ns;
  ++s.count;
  s.sum_ns += ns;
  s.max_ns = std::max(s.max_ns, ns);
  if (count_miss && ns > deadline_ns_) ++s.misses;
}

LatencySummary PolicyLoop::summarize(Series& s) const {
  LatencySummary r;
  r.total = s.count;
  r.count =
      static_cast<long>(std::min<std::size_t>(static_cast<std::size_t>(s.count), opt_.latency_capacity));
  r.deadline_misses = s.misses;
  r.max_us = s.max_ns * 1e-3;
  r.mean_us = s.count ? s.sum_ns * 1e-3 / s.count : 0;
  if (r.count == 0) return r;
  std::uint32_t* b = s.samples;
  std::uint32_t* e = s.samples + r.count;
  // Nearest-rank percentiles: the smallest sample with at least q of the samples at or below it.
  auto at = [&](double q) {
    long k = static_cast<long>(std::ceil(q * r.count)) - 1;
    k = std::clamp(k, 0l, r.count - 1);
    std::nth_element(b, b + k, e);
    return b[k] * 1e-3;
  };
  r.p50_us = at(0.5);
  r.p99_us = at(0.99);
  r.p999_us = at(0.999);
  return r;
}

void PolicyLoop::act(const Task& task, double action[kActionDim]) {
  const double* obs = task.observation();
  for (int i = 0; i < kObsDim; ++i) buffers_.input[i] = static_cast<float>(obs[i]);
  float y[kActionDim];
  bool saturated = false;
  const bool finite = policy_step(*model_, onehot_index_, buffers_, y, &saturated);
  faults_.saturated_actions += saturated;
  for (int i = 0; i < kActionDim; ++i) action[i] = y[i];
  if (!finite) {
    ++faults_.non_finite_action;
    for (int i = 0; i < kActionDim; ++i) action[i] = safe_action_[i];
    return;
  }
  // The last safe action: no hand motion, the same grip (so a held object is not dropped).
  safe_action_[3] = action[3];
}

EpisodeResult PolicyLoop::run_episode(std::uint64_t seed) {
  EpisodeResult r;
  Task& task = *task_;
  task.reset(seed);
  for (double& x : safe_action_) x = 0;
  r.faults = task.episode_faults();
  double action[kActionDim];
  Clock::time_point tick = Clock::now();
  for (int t = 0; t < opt_.max_steps && !task.frozen(); ++t) {
    if (opt_.realtime) {
      const Clock::time_point now = Clock::now();
      if (t > 0 && now > tick) {
        ++faults_.overruns;
        tick = now;
      } else if (t > 0) {
        const Clock::time_point wake = tick - std::chrono::nanoseconds(spin_ns_);
        if (wake > now) std::this_thread::sleep_until(wake);
        if (opt_.warm_weights) touched_ += mlp_touch(model_->mlp);
        while (Clock::now() < tick) {
        }
      }
      tick += std::chrono::nanoseconds(period_ns_);
    }
    const Clock::time_point t0 = Clock::now();
    act(task, action);
    const Clock::time_point t1 = Clock::now();
    const StepResult s = task.step(action);
    const Clock::time_point t2 = Clock::now();
    const std::uint32_t compute_ns = elapsed_ns(t0, t1);
    record(policy_, compute_ns, true);
    record(step_, elapsed_ns(t0, t2), false);
    if (compute_ns > deadline_ns_) ++faults_.deadline_misses;
    r.faults |= s.faults;
    r.steps = t + 1;
    if (s.success) {
      r.success = true;
      if (opt_.stop_at_success) break;
    }
  }
  if (r.faults & kFaultBadQacc) ++faults_.bad_qacc;
  if (r.faults & kFaultContactFull) ++faults_.contact_full;
  if (r.faults & kFaultConstraintFull) ++faults_.constraint_full;
  if (r.faults & kFaultBadState) ++faults_.bad_state;
  if (r.faults & (kFaultBadQacc | kFaultContactFull | kFaultConstraintFull | kFaultBadState))
    ++faults_.faulted_episodes;
  return r;
}

}  // namespace tdgr
