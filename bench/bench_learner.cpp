// The learner's speed on this machine: Adam training steps per second at batch 32, batched and
// single-input forwards, and the GFLOP/s reached against a (32x512)x(512x512) product, the machine's
// measured matrix-product peak for this shape. Prints one table; --json prints the same as JSON.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "runtime/rng.hpp"
#include "trainer/learner.hpp"

namespace {
using Clock = std::chrono::steady_clock;

template <class F>
double seconds_per_call(F&& f, double min_seconds) {
  f();  // warm up (first touch of buffers)
  long calls = 0;
  const auto t0 = Clock::now();
  double elapsed = 0;
  do {
    f();
    ++calls;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (elapsed < min_seconds);
  return elapsed / calls;
}

tdgr::nn::Matrix<float> random_matrix(int r, int c, tdgr::Rng& rng) {
  tdgr::nn::Matrix<float> m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.uniform(-1, 1));
  return m;
}
}  // namespace

int main(int argc, char** argv) {
  const bool json = argc > 1 && std::strcmp(argv[1], "--json") == 0;
  const double min_s = 2.0;
  tdgr::Rng rng(1);
  tdgr::Learner learner(tdgr::LearnerConfig{}, 1);
  const int batch = 32;
  const auto x = random_matrix(batch, 49, rng), t = random_matrix(batch, 4, rng);
  const double step_s = seconds_per_call([&] { learner.train_step(x, t); }, min_s);
  tdgr::nn::Matrix<float> y;
  const double fwd32_s = seconds_per_call([&] { learner.predict(x, y); }, min_s);
  const tdgr::MlpView view = learner.view();
  std::vector<float> scratch(view.scratch_floats());
  float out[4];
  const double fwd1_s = seconds_per_call([&] { tdgr::mlp_forward(view, x.data(), out, scratch.data()); }, min_s);

  const auto a = random_matrix(32, 512, rng), b = random_matrix(512, 512, rng);
  tdgr::nn::Matrix<float> c(32, 512);
  const double gemm_s = seconds_per_call([&] { c.noalias() = a * b; }, min_s);
  const double peak = 2.0 * 32 * 512 * 512 / gemm_s / 1e9;

  // Multiply-adds of the weight matrices: forward 2BW, backward 4BW (dW and dx; no dx for layer 1).
  const double w = 49.0 * 512 + 3 * 512.0 * 512 + 512.0 * 4;
  const double step_flops = 2 * batch * w + 4 * batch * w - 2 * batch * 49.0 * 512;
  const double step_gflops = step_flops / step_s / 1e9;
  if (json) {
    std::printf("{\"train_steps_per_s\": %.1f, \"forward_batch32_us\": %.1f, \"forward_batch1_us\": %.2f, "
                "\"gflops\": %.1f, \"gemm_peak_gflops\": %.1f}\n",
                1.0 / step_s, fwd32_s * 1e6, fwd1_s * 1e6, step_gflops, peak);
    return 0;
  }
  std::printf("learner 49-512x4-4 (%lld parameters), float32, one thread\n", learner.num_params());
  std::printf("%-34s %12s\n", "measure", "value");
  std::printf("%-34s %12.1f\n", "train steps/s (batch 32, Adam)", 1.0 / step_s);
  std::printf("%-34s %12.1f\n", "forward batch 32 (us)", fwd32_s * 1e6);
  std::printf("%-34s %12.2f\n", "forward batch 1, runtime (us)", fwd1_s * 1e6);
  std::printf("%-34s %12.1f\n", "train step GFLOP/s", step_gflops);
  std::printf("%-34s %12.1f\n", "(32x512)x(512x512) GFLOP/s (peak)", peak);
  std::printf("%-34s %11.0f%%\n", "share of peak", 100 * step_gflops / peak);
  return 0;
}
