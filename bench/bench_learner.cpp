// The learner's speed on this machine: Adam training steps per second at batch 32 on 1 and 2 threads,
// batched and single-input forwards, where a step's time goes (forward, backward, Adam), and the GFLOP/s
// reached against a (32x512)x(512x512) Eigen product on one thread, the machine's measured
// matrix-product peak for this shape. The thread counts are measured in interleaved rounds so that both
// see the same machine load; times are medians of single calls, as in the PyTorch peer.
// With adaptive threads (LearnerConfig::adaptive_threads), a 2-thread learner runs each step on one or
// two threads, whichever has been faster lately: on a loaded machine that is the faster of the two.
// usage: tdgr_bench_learner [--threads N] [--adaptive] [--seconds S] [--json]
//   default: 1 thread, 2 threads, 2 adaptive; --threads N: N threads only (with --adaptive: N adaptive)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bench_cli.hpp"
#include "bench/heap_counter.hpp"
#include "tdgr/rng.hpp"
#include "trainer/learner.hpp"

namespace {
using Clock = std::chrono::steady_clock;

double now_s() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

// Appends the duration of single calls of f to out for about `seconds`.
template <class F>
void sample(F&& f, double seconds, std::vector<double>& out) {
  const double end = now_s() + seconds;
  do {
    const double t0 = now_s();
    f();
    out.push_back(now_s() - t0);
  } while (now_s() < end);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

tdgr::nn::Matrix<float> random_matrix(int r, int c, tdgr::Rng& rng) {
  tdgr::nn::Matrix<float> m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.uniform(-1, 1));
  return m;
}

struct Run {
  int threads = 1;
  bool adaptive = false;
  std::unique_ptr<tdgr::Learner> learner;
  std::vector<double> step, grad, fwd32, adam;
  long heap_calls = 0, steps = 0;
};
}  // namespace

int main(int argc, char** argv) {
  bool json = false, adaptive = false;
  double seconds = 6.0;  // per configuration and measure, over all rounds
  int only = 0;
  CLI::App app{"learner training steps per second and GFLOP/s, 1 and 2 threads", "tdgr_bench_learner"};
  app.add_option("--threads", only, "measure this thread count only")->check(kPositive);
  app.add_flag("--adaptive", adaptive, "let the learner choose 1 or 2 threads per step");
  app.add_option("--seconds", seconds, "per configuration and measure")->check(kPositive);
  app.add_flag("--json", json, "one JSON object instead of the table");
  if (const int code = parse_bench_flags(app, argc, argv); code >= 0) return code;
  const int rounds = 6;
  const double slice = seconds / rounds / 4;  // four measures per round
  tdgr::Rng rng(1);
  const int batch = 32;
  const auto x = random_matrix(batch, 49, rng), t = random_matrix(batch, 4, rng);
  std::vector<std::pair<int, bool>> configs{{1, false}, {2, false}, {2, true}};
  if (only) configs = {{only, adaptive}};
  std::vector<Run> runs;
  for (const auto& [th, adapt] : configs) {
    Run r;
    r.threads = th;
    r.adaptive = adapt;
    tdgr::LearnerConfig cfg;
    cfg.threads = th;
    cfg.adaptive_threads = adapt;
    r.learner = std::make_unique<tdgr::Learner>(cfg, 1);
    for (int i = 0; i < 50; ++i) r.learner->train_step(x, t);  // warm up: first touch of every buffer
    for (auto* v : {&r.step, &r.grad, &r.fwd32, &r.adam}) v->reserve(1 << 18);  // no heap calls while timing
    runs.push_back(std::move(r));
  }
  tdgr::nn::Matrix<float> y(batch, 4);
  const auto a = random_matrix(32, 512, rng), b = random_matrix(512, 512, rng);
  tdgr::nn::Matrix<float> c(32, 512);
  std::vector<double> gemm, fwd1;
  const tdgr::MlpView view = runs[0].learner->view();
  std::vector<float> scratch(view.scratch_floats());
  float out[4];

  for (int round = 0; round < rounds; ++round) {
    for (Run& r : runs) {
      tdgr::Learner& l = *r.learner;
      l.enable_timing(true);
      const long h0 = tdgr::bench::heap_calls();
      const size_t n0 = r.step.size();
      sample([&] { l.train_step(x, t); }, slice, r.step);
      r.heap_calls += tdgr::bench::heap_calls() - h0;
      r.steps += static_cast<long>(r.step.size() - n0);
      l.enable_timing(false);
      sample([&] { l.compute_gradients(x, t); }, slice, r.grad);
      sample([&] { l.optimizer().step(); }, slice / 2, r.adam);  // the separate one-pass Adam, for scale
      sample([&] { l.predict(x, y); }, slice, r.fwd32);
    }
    sample([&] { c.noalias() = a * b; }, slice / 2, gemm);
    sample([&] { tdgr::mlp_forward(view, x.data(), out, scratch.data()); }, slice / 2, fwd1);
  }

  const double peak = 2.0 * 32 * 512 * 512 / median(gemm) / 1e9;
  // Multiply-adds of the weight matrices: forward 2BW, backward 4BW (dW and dx; no dx for layer 1).
  const double w = 49.0 * 512 + 3 * 512.0 * 512 + 512.0 * 4;
  const double fwd_flops = 2 * batch * w, bwd_flops = 4 * batch * w - 2 * batch * 49.0 * 512;
  const double step_flops = fwd_flops + bwd_flops;
  const double params = static_cast<double>(runs[0].learner->num_params());
  const double adam_bytes = params * 7 * 4;  // p, g, m, v read; p, m, v written
  const double f1 = median(fwd1);

  if (json) {
    for (const Run& r : runs) {
      const tdgr::LearnerTiming tm = r.learner->timing();
      const double st = median(r.step), gr = median(r.grad);
      std::printf(
          "{\"threads\": %d, \"adaptive\": %s, \"train_steps_per_s\": %.1f, \"forward_batch32_us\": %.1f, "
          "\"forward_batch1_us\": %.2f, \"gflops\": %.1f, \"gemm_peak_gflops\": %.1f, "
          "\"forward_us\": %.1f, \"backward_adam_us\": %.1f, \"gradient_step_us\": %.1f, "
          "\"adam_fused_us\": %.1f, \"adam_separate_us\": %.1f, \"heap_calls_per_step\": %.3f}\n",
          r.threads, r.adaptive ? "true" : "false", 1.0 / st, median(r.fwd32) * 1e6, f1 * 1e6,
          step_flops / st / 1e9, peak, tm.forward_s / tm.steps * 1e6, tm.backward_s / tm.steps * 1e6,
          gr * 1e6, (st - gr) * 1e6, median(r.adam) * 1e6, double(r.heap_calls) / double(r.steps));
    }
    return 0;
  }
  std::printf("learner 49-512x4-4 (%.0f parameters), float32, batch %d\n", params, batch);
  std::printf(
      "per step: %.1f MFLOP (forward %.1f, backward %.1f); Adam moves %.1f MB (7 x 4 B per parameter)\n",
      step_flops / 1e6, fwd_flops / 1e6, bwd_flops / 1e6, adam_bytes / 1e6);
  std::printf("%-44s", "measure");
  for (const Run& r : runs) {
    const std::string name = std::to_string(r.threads) + (r.adaptive       ? " adaptive"
                                                          : r.threads == 1 ? " thread"
                                                                           : " threads");
    std::printf(" %12s", name.c_str());
  }
  std::printf("\n");
  auto row = [&](const char* name, const char* fmt, auto value) {
    std::printf("%-44s", name);
    for (const Run& r : runs) std::printf(fmt, value(r));
    std::printf("\n");
  };
  row("train steps/s (batch 32, Adam)", " %12.1f", [&](const Run& r) { return 1.0 / median(r.step); });
  row("  step (us)", " %12.1f", [&](const Run& r) { return median(r.step) * 1e6; });
  row("  forward + loss (us, mean)", " %12.1f", [&](const Run& r) {
    const tdgr::LearnerTiming tm = r.learner->timing();
    return tm.forward_s / tm.steps * 1e6;
  });
  row("  backward with fused Adam (us, mean)", " %12.1f", [&](const Run& r) {
    const tdgr::LearnerTiming tm = r.learner->timing();
    return tm.backward_s / tm.steps * 1e6;
  });
  row("  gradient-only step, no Adam (us)", " %12.1f", [&](const Run& r) { return median(r.grad) * 1e6; });
  row("  Adam in the step (us, step - gradient-only)", " %12.1f",
      [&](const Run& r) { return (median(r.step) - median(r.grad)) * 1e6; });
  row("  Adam::step() on its own, 1 thread (us)", " %12.1f",
      [&](const Run& r) { return median(r.adam) * 1e6; });
  row("  Adam::step() on its own (GB/s)", " %12.1f",
      [&](const Run& r) { return adam_bytes / median(r.adam) / 1e9; });
  row("forward batch 32 (us)", " %12.1f", [&](const Run& r) { return median(r.fwd32) * 1e6; });
  row("forward batch 1, runtime mlp_forward (us)", " %12.2f", [&](const Run&) { return f1 * 1e6; });
  row("train step GFLOP/s", " %12.1f", [&](const Run& r) { return step_flops / median(r.step) / 1e9; });
  row("share of the 1-thread GEMM peak", " %11.0f%%",
      [&](const Run& r) { return 100 * step_flops / median(r.step) / 1e9 / peak; });
  if (tdgr::bench::kCountsHeap)
    row("heap calls per train step (steady state)", " %12.3f",
        [&](const Run& r) { return double(r.heap_calls) / double(r.steps); });
  std::printf("(32x512)x(512x512) Eigen GFLOP/s, 1 thread (peak): %.1f\n", peak);
  return 0;
}
