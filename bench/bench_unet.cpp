// The temporal U-net denoiser's speed on this machine, float32, one thread: training steps per second at
// batch 32 (forward, L1 epsilon loss over the 39 state channels, backward, Adam) and windows per second
// of one denoiser evaluation at batch 64 (one step of the 1000-step sampler), for the default, the
// small CPU and the paper configurations. Beside them, the PyTorch peer (shared/bench/torch_unet_peer.py
// through torch_peer.sh: Debian's torch 1.13 with OpenBLAS) measured on this machine with --threads 1
// --sample-batch 64, best of two runs on 2025-12-13 (its attention norm is GroupNorm(1) rather than the
// reference's channel LayerNorm, at the same cost). The platform notes' two-thread peer figures: paper
// 2.3 steps/s and 319 windows/s; dim 32 x1,2,4: 29.6 steps/s and 7,369 windows/s.
//
//   tdgr_bench_unet [--json] [--only default|small|paper] [--dim D --mults 1,2,4 [--attention] [--no-traj]]
// --dim/--mults bench one custom configuration instead (to size the default).
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/rng.hpp"
#include "trainer/diffusion/temporal_unet.hpp"
#include "trainer/nn/adam.hpp"
#include "trainer/nn/losses.hpp"

namespace {
using Clock = std::chrono::steady_clock;
using tdgr::diffusion::TemporalUnet;
using tdgr::diffusion::TemporalUnetConfig;
using Mat = tdgr::nn::Matrix<float>;

double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Median wall-clock and thread-CPU seconds per call over at least min_seconds and min_calls. The CPU
// time is the steadier number when other work shares the machine.
struct Timing {
  double wall = 0, cpu = 0;
};
template <class F>
Timing seconds_per_call(F&& f, double min_seconds, int min_calls) {
  f();  // warm up: first touch of every buffer
  std::vector<double> wall, cpu;
  const auto start = Clock::now();
  do {
    const auto t0 = Clock::now();
    const double c0 = thread_cpu_seconds();
    f();
    cpu.push_back(thread_cpu_seconds() - c0);
    wall.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  } while (std::chrono::duration<double>(Clock::now() - start).count() < min_seconds ||
           static_cast<int>(wall.size()) < min_calls);
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  return {median(wall), median(cpu)};
}

Mat random_matrix(Eigen::Index r, Eigen::Index c, tdgr::Rng& rng) {
  Mat m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.uniform(-1, 1));
  return m;
}

struct Result {
  std::string name, layout;
  long long params = 0;
  double train_steps_per_s = 0, windows_per_s = 0;          // wall clock
  double train_steps_per_cpu_s = 0, windows_per_cpu_s = 0;  // thread CPU time
  double peer_steps_per_s = 0, peer_windows_per_s = 0;      // 0: no peer number
};

std::string layout_of(const TemporalUnetConfig& c) {
  std::ostringstream s;
  s << "dim " << c.dim << " x";
  for (size_t i = 0; i < c.dim_mults.size(); ++i) s << (i ? "," : "") << c.dim_mults[i];
  if (c.attention) s << " attn";
  s << (c.traj_time ? " t-DGR" : " DGR");
  return s.str();
}

Result run(const std::string& name, const TemporalUnetConfig& cfg, double min_s) {
  Result r;
  r.name = name;
  r.layout = layout_of(cfg);
  TemporalUnet<float> net(cfg, 1);
  r.params = net.num_params();
  tdgr::Rng rng(2);
  const int S = cfg.state_channels * cfg.horizon;

  // Training at batch 32: random windows, one-hot conditions, t and trajectory times.
  const int B = 32;
  const Mat x = random_matrix(B, S, rng), target = random_matrix(B, S, rng);
  Mat cond = Mat::Zero(B, cfg.cond_channels), eps, d_eps;
  std::vector<double> t(B), j(B);
  for (int b = 0; b < B; ++b) {
    if (cfg.cond_channels > 0) cond(b, b % cfg.cond_channels) = 1;
    t[b] = static_cast<double>((b * 131) % 1000);
    j[b] = static_cast<double>((b * 7) % 180);
  }
  tdgr::diffusion::DenoiserInput<float> in{&x, &t, &j, &cond};
  tdgr::nn::Adam<float> adam(net.params(), tdgr::nn::AdamConfig{});
  const tdgr::nn::ParamList<float> params = net.params();
  const Timing step = seconds_per_call(
      [&] {
        tdgr::nn::zero_grads(params);
        net.forward(in, eps);
        tdgr::nn::l1_loss(eps, target, &d_eps);
        net.backward(d_eps);
        adam.step();
      },
      min_s, 3);
  r.train_steps_per_s = 1.0 / step.wall;
  r.train_steps_per_cpu_s = 1.0 / step.cpu;

  // One denoiser evaluation at batch 64.
  const int BS = 64;
  const Mat xs = random_matrix(BS, S, rng);
  Mat conds = Mat::Zero(BS, cfg.cond_channels), out;
  std::vector<double> ts(BS, 500.0), js(BS);
  for (int b = 0; b < BS; ++b) {
    if (cfg.cond_channels > 0) conds(b, b % cfg.cond_channels) = 1;
    js[b] = static_cast<double>((b * 3) % 180);
  }
  tdgr::diffusion::DenoiserInput<float> ins{&xs, &ts, &js, &conds};
  const Timing fwd = seconds_per_call([&] { net.forward(ins, out); }, min_s, 3);
  r.windows_per_s = BS / fwd.wall;
  r.windows_per_cpu_s = BS / fwd.cpu;
  return r;
}

std::vector<int> parse_ints(const char* s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::atoi(item.c_str()));
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  bool json = false, custom = false;
  std::string only;
  TemporalUnetConfig custom_cfg = TemporalUnetConfig::cpu_small();  // attention off unless --attention
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json")
      json = true;
    else if (a == "--only" && i + 1 < argc)
      only = argv[++i];
    else if (a == "--dim" && i + 1 < argc)
      custom = true, custom_cfg.dim = std::atoi(argv[++i]);
    else if (a == "--mults" && i + 1 < argc)
      custom = true, custom_cfg.dim_mults = parse_ints(argv[++i]);
    else if (a == "--attention")
      custom_cfg.attention = true;
    else if (a == "--no-traj")
      custom_cfg.traj_time = false;
    else {
      std::fprintf(stderr,
                   "usage: %s [--json] [--only default|small|paper]"
                   " [--dim D --mults a,b,c [--attention] [--no-traj]]\n",
                   argv[0]);
      return 2;
    }
  }
  const double min_s = 2.0;
  std::vector<Result> results;
  if (custom) {
    results.push_back(run("custom", custom_cfg, min_s));
  } else {
    struct Preset {
      const char* name;
      TemporalUnetConfig cfg;
      double peer_steps, peer_windows;  // torch_unet_peer.py, one thread, this machine
    };
    const Preset presets[] = {{"default", TemporalUnetConfig::default_config(), 10.9, 1462},
                              {"small", TemporalUnetConfig::cpu_small(), 31.2, 3910},
                              {"paper", TemporalUnetConfig::paper(), 1.1, 142}};
    for (const Preset& p : presets) {
      if (!only.empty() && only != p.name) continue;
      Result r = run(p.name, p.cfg, min_s);
      r.peer_steps_per_s = p.peer_steps;
      r.peer_windows_per_s = p.peer_windows;
      results.push_back(r);
    }
  }

  if (json) {
    std::printf("{\"threads\": 1, \"train_batch\": 32, \"denoise_batch\": 64, \"configs\": [");
    for (size_t i = 0; i < results.size(); ++i) {
      const Result& r = results[i];
      std::printf(
          "%s{\"name\": \"%s\", \"layout\": \"%s\", \"params\": %lld, \"train_steps_per_s\": %.2f, "
          "\"denoise_windows_per_s\": %.1f, \"train_steps_per_cpu_s\": %.2f, "
          "\"denoise_windows_per_cpu_s\": %.1f, "
          "\"peer_train_steps_per_s\": %.1f, "
          "\"peer_denoise_windows_per_s\": %.0f}",
          i ? ", " : "", r.name.c_str(), r.layout.c_str(), r.params, r.train_steps_per_s, r.windows_per_s,
          r.train_steps_per_cpu_s, r.windows_per_cpu_s, r.peer_steps_per_s, r.peer_windows_per_s);
    }
    std::printf("]}\n");
    return 0;
  }
  std::printf(
      "temporal U-net denoiser, float32, one thread; train = batch 32 (L1 eps loss, Adam), "
      "denoise = one evaluation at batch 64\n");
  std::printf(
      "peer = PyTorch 1.13 torch_unet_peer.py, one thread, measured on this machine (see the source)\n");
  std::printf("(wall = wall clock; cpu = this thread's CPU time, steadier when the machine is shared)\n");
  std::printf("%-8s %-28s %10s %10s %10s %10s %10s %10s %10s\n", "config", "layout", "params", "train/s",
              "(cpu)", "windows/s", "(cpu)", "peer tr/s", "peer win/s");
  for (const Result& r : results) {
    std::printf("%-8s %-28s %10lld %10.2f %10.2f %10.0f %10.0f", r.name.c_str(), r.layout.c_str(), r.params,
                r.train_steps_per_s, r.train_steps_per_cpu_s, r.windows_per_s, r.windows_per_cpu_s);
    if (r.peer_steps_per_s > 0)
      std::printf(" %10.1f %10.0f\n", r.peer_steps_per_s, r.peer_windows_per_s);
    else
      std::printf(" %10s %10s\n", "-", "-");
  }
  return 0;
}
