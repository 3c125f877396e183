// The temporal U-net denoiser's speed on this machine, float32, one thread (or a team of
// --train-threads, as the trainer's generator uses: trainer/thread_team.hpp): training steps per second at
// batch 32 (forward, L1 epsilon loss over the 39 state channels, backward, Adam) and windows per second
// of one denoiser evaluation at batch 64 (one step of the 1000-step sampler), for the layouts quarter
// (the paper's at a quarter width), small (the default preset's) and paper
// (trainer/replay/window_generator.cpp). Beside them, the PyTorch peer (shared/bench/torch_unet_peer.py
// through torch_peer.sh: Debian's torch 1.13 with OpenBLAS) measured on this machine with --threads 1
// --sample-batch 64, best of two runs on 2025-12-13 (its attention norm is GroupNorm(1) rather than the
// reference's channel LayerNorm, at the same cost). The platform notes' two-thread peer figures: paper
// 2.3 steps/s and 319 windows/s; dim 32 x1,2,4: 29.6 steps/s and 7,369 windows/s.
//
//
// A second table times end-to-end sampling, GaussianDiffusion::sample with the same three nets (weights
// as initialised: the cost does not depend on them), conditioned on a task one-hot and a trajectory
// timestep per window: DDPM over all T = 1000 steps and DDIM with K steps (--ddim-steps, 10 and 50 by
// default), at 1 and 2 sampling threads (SampleOptions::threads), --windows windows per measurement (64)
// in chunks of --chunk (half of them, so both threads get work; the same chunks at every thread count).
// Runs under a second are repeated to a second and the median kept. Full DDPM with the paper net takes
// minutes here, so unless --full-paper-ddpm its row is extrapolated: DDPMs of N = --paper-ddpm-evals
// steps (50) and N / 5 are timed, fitted as a fixed cost plus a cost per network evaluation, and the
// fit taken to T; the row says so. Samples are checked to be finite and bitwise identical across
// thread counts (as GaussianDiffusion promises). No FLOP count: the code has none for the U-net.
//
//   tdgr_bench_unet [--json] [--configs quarter,small,paper] [--only NAME] [--sampling-only | --no-sampling]
//                   [--windows N] [--chunk N] [--ddim-steps 10,50] [--threads 1,2]
//                   [--full-paper-ddpm | --paper-ddpm-evals N]
//                   [--dim D --mults 1,2,4 [--attention] [--no-traj]]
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

#include "bench/bench_cli.hpp"
#include "bench/heap_counter.hpp"
#include "tdgr/rng.hpp"
#include "trainer/diffusion/gaussian_diffusion.hpp"
#include "trainer/diffusion/temporal_unet.hpp"
#include "trainer/nn/adam.hpp"
#include "trainer/nn/losses.hpp"
#include "trainer/thread_team.hpp"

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
  double heap_per_step = 0, heap_per_eval = 0;              // heap calls, steady state (after warm-up)
};

// Heap calls per call of f, over `calls` calls after the timing's warm-up.
template <class F>
double heap_calls_per_call(F&& f, int calls) {
  const long h0 = tdgr::bench::heap_calls();
  for (int i = 0; i < calls; ++i) f();
  return double(tdgr::bench::heap_calls() - h0) / calls;
}

std::string layout_of(const TemporalUnetConfig& c) {
  std::ostringstream s;
  s << "dim " << c.dim << " x";
  for (size_t i = 0; i < c.dim_mults.size(); ++i) s << (i ? "," : "") << c.dim_mults[i];
  if (c.attention) s << " attn";
  s << (c.traj_time ? " t-DGR" : " DGR");
  return s.str();
}

Result run(const std::string& name, const TemporalUnetConfig& cfg, double min_s, int team_threads,
           int shards) {
  // With --train-threads N the step runs on a team of N, as the trainer's generator does
  // (trainer/thread_team.hpp); the arithmetic is the same as on one thread. With --train-shards S the
  // step is the trainer's own (GaussianDiffusion: t and noise drawn, the target, the loss): S = 1 its
  // train_step on the team, S > 1 its train_step_sharded (as --gen-shards), the team running the shards
  // and splitting no product. Without it (0), the bare forward, backward and Adam of earlier tables.
  tdgr::ThreadTeam team(team_threads);
  const tdgr::TeamScope scope(team_threads > 1 && shards <= 1 ? &team : nullptr);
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
  tdgr::diffusion::GaussianDiffusion diffusion{tdgr::diffusion::DiffusionConfig{}};
  std::vector<tdgr::diffusion::ShardReplica> replicas;
  for (int s = 1; s < shards; ++s) replicas.emplace_back(net);
  tdgr::Rng draws(3);
  const auto train_step = [&] {
    if (shards > 1) {
      diffusion.train_step_sharded(net, replicas, adam, x, &cond, &j, draws, &team);
      return;
    }
    if (shards == 1) {
      diffusion.train_step(net, adam, x, &cond, &j, draws);
      return;
    }
    tdgr::nn::zero_grads(params);
    net.forward(in, eps);
    tdgr::nn::l1_loss(eps, target, &d_eps);
    net.backward(d_eps);
    adam.step(tdgr::active_team());
  };
  const Timing step = seconds_per_call(train_step, min_s, 3);
  r.heap_per_step = heap_calls_per_call(train_step, 3);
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
  const auto denoise = [&] { net.forward(ins, out); };
  const Timing fwd = seconds_per_call(denoise, min_s, 3);
  r.heap_per_eval = heap_calls_per_call(denoise, 3);
  r.windows_per_s = BS / fwd.wall;
  r.windows_per_cpu_s = BS / fwd.cpu;
  return r;
}

// ---------------------------------------------------------------------------------------------------
// End-to-end sampling.
using tdgr::diffusion::GaussianDiffusion;
using tdgr::diffusion::SampleOptions;
using tdgr::diffusion::Sampler;
using tdgr::diffusion::SampleResult;

double process_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct SamplingOptions {
  int windows = 64, chunk = 0;  // chunk 0: ceil(windows / 2)
  std::vector<int> ddim_steps{10, 50}, threads{1, 2};
  bool full_paper_ddpm = false;
  int paper_ddpm_evals = 50;  // the truncated DDPM that the paper row is extrapolated from
  double min_seconds = 1.0;   // shorter runs are repeated to this and the median kept
};

struct SamplingRow {
  std::string config, sampler;
  int evals = 0;  // network evaluations per window (SampleResult::evals_per_sample of the full sampler)
  int threads = 0, windows = 0, runs = 0;
  double wall = 0, cpu = 0;         // seconds per measurement (median); process CPU time over all threads
  int extrapolated_from = 0;        // > 0: wall and cpu extrapolated from a DDPM of this many evaluations
  int extrapolated_from_short = 0;  // > 0: and one of this many (a fixed + per-evaluation fit)
  double speedup = 1;               // DDPM's wall at the same thread count / this wall
  bool finite = true, identical = true;  // finite samples; bitwise equal to the one-thread samples
};

// Times diff.sample over `windows` windows: once, or repeated to min_seconds (median).
SamplingRow time_sample(const GaussianDiffusion& diff, TemporalUnet<float>& net, const Mat& cond,
                        const std::vector<double>& traj, const SampleOptions& opt, int windows,
                        double min_seconds, SampleResult& last) {
  std::vector<double> wall, cpu;
  double total = 0;
  do {
    const auto t0 = Clock::now();
    const double c0 = process_cpu_seconds();
    last = diff.sample(net, windows, &cond, &traj, opt);
    cpu.push_back(process_cpu_seconds() - c0);
    wall.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    total += wall.back();
  } while (total < min_seconds);
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  SamplingRow r;
  r.threads = opt.threads;
  r.windows = windows;
  r.runs = static_cast<int>(wall.size());
  r.wall = median(wall);
  r.cpu = median(cpu);
  r.evals = last.evals_per_sample;
  r.finite = last.x.allFinite();
  return r;
}

void run_sampling(const std::string& name, const TemporalUnetConfig& cfg, const SamplingOptions& so,
                  std::vector<SamplingRow>& rows) {
  TemporalUnet<float> net(cfg, 1);
  const int n = so.windows;
  const int chunk = so.chunk > 0 ? so.chunk : (n + 1) / 2;
  Mat cond = Mat::Zero(n, cfg.cond_channels);
  std::vector<double> traj(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (cfg.cond_channels > 0) cond(i, i % cfg.cond_channels) = 1;  // task i mod 10
    traj[static_cast<size_t>(i)] = static_cast<double>((i * 37) % 200);
  }
  {  // warm up: first touch of the net's buffers at the chunk's batch
    tdgr::Rng rng(3);
    const Mat x = random_matrix(chunk, net.data_dim(), rng);
    Mat cc = cond.topRows(std::min(chunk, n)), eps;
    std::vector<double> t(static_cast<size_t>(chunk), 500.0), j(traj.begin(), traj.begin() + chunk);
    net.forward({&x, &t, &j, &cc}, eps);
  }
  const GaussianDiffusion diff;  // T = 1000, the cosine schedule, clipped x0
  const int T = diff.timesteps();
  const bool extrapolate = name == "paper" && !so.full_paper_ddpm && so.paper_ddpm_evals < T;

  struct Variant {
    Sampler sampler;
    int k;
  };
  std::vector<Variant> variants{{Sampler::DDPM, 0}};
  for (int k : so.ddim_steps) variants.push_back({Sampler::DDIM, k});
  std::vector<double> ddpm_wall(so.threads.size(), 0);
  for (const Variant& v : variants) {
    SampleResult first;
    for (size_t ti = 0; ti < so.threads.size(); ++ti) {
      SampleOptions opt;
      opt.sampler = v.sampler;
      opt.ddim_steps = v.k;
      opt.threads = so.threads[ti];
      opt.chunk = chunk;
      opt.seed = 7;
      SampleResult res;
      SamplingRow r;
      if (v.sampler == Sampler::DDPM && extrapolate) {
        // Two truncated DDPMs, of N and N / 5 evaluations: the fit wall = fixed + per_eval * evals keeps
        // the per-call cost (the threads' net clones) from being scaled with the evaluations.
        auto truncated = [&](int evals, SampleResult& out) {
          tdgr::diffusion::DiffusionConfig short_cfg;
          short_cfg.timesteps = evals;
          const GaussianDiffusion short_diff(short_cfg);
          return time_sample(short_diff, net, cond, traj, opt, n, so.min_seconds, out);
        };
        const int N = so.paper_ddpm_evals, N0 = std::max(1, N / 5);
        r = truncated(N, res);
        r.extrapolated_from = N;
        double fixed_wall = 0, fixed_cpu = 0;
        if (N0 < N) {
          SampleResult unused;
          const SamplingRow r0 = truncated(N0, unused);
          const double per_wall = (r.wall - r0.wall) / (N - N0), per_cpu = (r.cpu - r0.cpu) / (N - N0);
          if (per_wall > 0 && per_cpu > 0) {  // else (noise): plain scaling
            fixed_wall = r.wall - N * per_wall;
            fixed_cpu = r.cpu - N * per_cpu;
            r.extrapolated_from_short = N0;
          }
        }
        r.wall = fixed_wall + (r.wall - fixed_wall) * T / N;
        r.cpu = fixed_cpu + (r.cpu - fixed_cpu) * T / N;
        r.evals = T;
      } else {
        r = time_sample(diff, net, cond, traj, opt, n, so.min_seconds, res);
      }
      r.config = name;
      r.sampler =
          v.sampler == Sampler::DDPM ? "DDPM T=" + std::to_string(T) : "DDIM K=" + std::to_string(v.k);
      if (ti == 0)
        first = std::move(res);
      else
        r.identical = res.x.rows() == first.x.rows() && (res.x.array() == first.x.array()).all();
      if (v.sampler == Sampler::DDPM) ddpm_wall[ti] = r.wall;
      r.speedup = ddpm_wall[ti] / r.wall;
      rows.push_back(r);
    }
  }
}

void print_sampling(const std::vector<SamplingRow>& rows, const SamplingOptions& so) {
  const int chunk = so.chunk > 0 ? so.chunk : (so.windows + 1) / 2;
  std::printf(
      "\nend-to-end sampling: GaussianDiffusion::sample with the temporal U-net (float32, cosine schedule, "
      "clipped x0), conditioned on a task one-hot and a trajectory timestep; %d windows per measurement "
      "in chunks of %d; runs under %.0f s repeated and the median kept\n",
      so.windows, chunk, so.min_seconds);
  std::printf(
      "(cpu s = process CPU time over all threads; vs DDPM = DDPM's wall time at the same thread count / "
      "this row's)\n");
  std::printf("%-8s %-12s %12s %7s %7s %9s %9s %10s %8s  %s\n", "config", "sampler", "evals/window",
              "threads", "windows", "wall s", "(cpu s)", "windows/s", "vs DDPM", "note");
  bool all_finite = true, all_identical = true;
  for (const SamplingRow& r : rows) {
    std::string note;
    if (r.extrapolated_from > 0)
      note = "extrapolated from " +
             (r.extrapolated_from_short > 0 ? "runs of " + std::to_string(r.extrapolated_from_short) + " and "
                                            : std::string()) +
             std::to_string(r.extrapolated_from) + " evaluations";
    else if (r.runs > 1)
      note = "median of " + std::to_string(r.runs) + " runs";
    if (!r.finite) note += note.empty() ? "NON-FINITE SAMPLES" : "; NON-FINITE SAMPLES";
    if (!r.identical) note += note.empty() ? "differs from 1 thread" : "; differs from 1 thread";
    all_finite = all_finite && r.finite;
    all_identical = all_identical && r.identical;
    std::printf("%-8s %-12s %12d %7d %7d %9.3f %9.3f %10.2f %7.1fx%s%s\n", r.config.c_str(),
                r.sampler.c_str(), r.evals, r.threads, r.windows, r.wall, r.cpu, r.windows / r.wall,
                r.speedup, note.empty() ? "" : "  ", note.c_str());
  }
  std::printf("samples finite: %s; bitwise identical across thread counts: %s\n", all_finite ? "yes" : "NO",
              all_identical ? "yes" : "NO");
}
}  // namespace

int main(int argc, char** argv) {
  bool json = false, custom = false, sampling = true, denoiser = true;
  std::vector<std::string> configs;  // empty: all three
  SamplingOptions so;
  TemporalUnetConfig custom_cfg = TemporalUnetConfig::small();  // attention off unless --attention
  bool sampling_only = false, no_sampling = false;
  int train_threads = 1, train_shards = 0;
  CLI::App app{"U-net denoiser training and sampling speed beside the PyTorch peer's figures",
               "tdgr_bench_unet"};
  app.add_flag("--json", json, "one JSON object instead of the tables");
  app.add_option("--configs,--only", configs, "layouts: quarter, small, paper (default: all)")
      ->delimiter(',');
  app.add_flag("--sampling-only", sampling_only, "only the sampling table");
  app.add_flag("--no-sampling", no_sampling, "no sampling table");
  app.add_option("--windows", so.windows, "windows sampled per measure");
  app.add_option("--chunk", so.chunk, "windows per sampling chunk (0: all)");
  app.add_option("--ddim-steps", so.ddim_steps, "DDIM step counts")->delimiter(',');
  app.add_option("--threads", so.threads, "thread counts")->delimiter(',');
  app.add_option("--train-threads", train_threads, "threads of the training step and denoiser table (a team)")
      ->check(CLI::Range(1, 256));
  app.add_option(
         "--train-shards", train_shards,
         "time the trainer's step (1) or its batch cut into this many shards, each a whole pass on one of "
         "the team's threads (0: the bare forward, backward and Adam)")
      ->check(CLI::Range(0, 32));
  app.add_flag("--full-paper-ddpm", so.full_paper_ddpm, "time the paper U-net's full DDPM");
  app.add_option("--paper-ddpm-evals", so.paper_ddpm_evals, "denoiser evaluations timed for paper DDPM");
  CLI::Option* dim = app.add_option("--dim", custom_cfg.dim, "a custom layout's base width");
  CLI::Option* mults =
      app.add_option("--mults", custom_cfg.dim_mults, "a custom layout's width multipliers")->delimiter(',');
  app.add_flag("--attention", custom_cfg.attention, "a custom layout with attention");
  bool no_traj = false;
  app.add_flag("--no-traj", no_traj, "a custom layout without trajectory-time conditioning");
  if (const int code = parse_bench_flags(app, argc, argv); code >= 0) return code;
  if (no_traj) custom_cfg.traj_time = false;
  custom = dim->count() > 0 || mults->count() > 0;
  if (sampling_only) denoiser = false, sampling = true;
  if (no_sampling) sampling = false;
  auto positive = [](const std::vector<int>& v) {
    return !v.empty() && std::all_of(v.begin(), v.end(), [](int x) { return x > 0; });
  };
  for (const std::string& c : configs)
    if (c != "quarter" && c != "small" && c != "paper") {
      std::fprintf(stderr, "%s: unknown config '%s' (quarter, small, paper)\n", argv[0], c.c_str());
      return 2;
    }
  if (so.windows < 1 || so.chunk < 0 || so.paper_ddpm_evals < 1 || !positive(so.ddim_steps) ||
      !positive(so.threads)) {
    std::fprintf(stderr,
                 "%s: --windows, --paper-ddpm-evals, --ddim-steps and --threads take positive numbers\n",
                 argv[0]);
    return 2;
  }
  auto wanted = [&](const std::string& name) {
    return configs.empty() || std::find(configs.begin(), configs.end(), name) != configs.end();
  };
  const double min_s = 2.0;
  std::vector<Result> results;
  std::vector<SamplingRow> sampling_rows;
  if (custom) {
    if (denoiser) results.push_back(run("custom", custom_cfg, min_s, train_threads, train_shards));
    if (sampling) run_sampling("custom", custom_cfg, so, sampling_rows);
  } else {
    struct Preset {
      const char* name;
      TemporalUnetConfig cfg;
      double peer_steps, peer_windows;  // torch_unet_peer.py, one thread, this machine
    };
    const Preset presets[] = {{"quarter", TemporalUnetConfig::quarter_paper(), 10.9, 1462},
                              {"small", TemporalUnetConfig::small(), 31.2, 3910},
                              {"paper", TemporalUnetConfig::paper(), 1.1, 142}};
    if (denoiser)
      for (const Preset& p : presets) {
        if (!wanted(p.name)) continue;
        Result r = run(p.name, p.cfg, min_s, train_threads, train_shards);
        r.peer_steps_per_s = p.peer_steps;
        r.peer_windows_per_s = p.peer_windows;
        results.push_back(r);
      }
    if (sampling)
      for (const Preset& p : presets)
        if (wanted(p.name)) run_sampling(p.name, p.cfg, so, sampling_rows);
  }

  if (json) {
    std::printf("{");
    if (denoiser) {
      std::printf("\"threads\": %d, \"train_batch\": 32, \"denoise_batch\": 64, \"configs\": [",
                  train_threads);
      for (size_t i = 0; i < results.size(); ++i) {
        const Result& r = results[i];
        std::printf(
            "%s{\"name\": \"%s\", \"layout\": \"%s\", \"params\": %lld, \"train_steps_per_s\": %.2f, "
            "\"denoise_windows_per_s\": %.1f, \"train_steps_per_cpu_s\": %.2f, "
            "\"denoise_windows_per_cpu_s\": %.1f, "
            "\"peer_train_steps_per_s\": %.1f, "
            "\"peer_denoise_windows_per_s\": %.0f, \"heap_calls_per_train_step\": %.1f, "
            "\"heap_calls_per_denoise\": %.1f}",
            i ? ", " : "", r.name.c_str(), r.layout.c_str(), r.params, r.train_steps_per_s, r.windows_per_s,
            r.train_steps_per_cpu_s, r.windows_per_cpu_s, r.peer_steps_per_s, r.peer_windows_per_s,
            r.heap_per_step, r.heap_per_eval);
      }
      std::printf("]");
    }
    if (sampling) {
      std::printf("%s\"sampling\": [", denoiser ? ", " : "");
      for (size_t i = 0; i < sampling_rows.size(); ++i) {
        const SamplingRow& r = sampling_rows[i];
        std::printf(
            "%s{\"config\": \"%s\", \"sampler\": \"%s\", \"evals_per_window\": %d, \"threads\": %d, "
            "\"windows\": %d, \"wall_s\": %.4f, \"cpu_s\": %.4f, \"windows_per_s\": %.3f, "
            "\"speedup_vs_ddpm\": %.2f, \"extrapolated_from_evals\": %d, \"extrapolated_from_short_evals\": "
            "%d, \"runs\": %d, \"finite\": %s, "
            "\"identical_across_threads\": %s}",
            i ? ", " : "", r.config.c_str(), r.sampler.c_str(), r.evals, r.threads, r.windows, r.wall, r.cpu,
            r.windows / r.wall, r.speedup, r.extrapolated_from, r.extrapolated_from_short, r.runs,
            r.finite ? "true" : "false", r.identical ? "true" : "false");
      }
      std::printf("]");
    }
    std::printf("}\n");
    return 0;
  }
  if (denoiser) {
    std::printf(
        "temporal U-net denoiser, float32, %d thread%s; train = batch 32 (L1 eps loss, Adam), "
        "denoise = one evaluation at batch 64\n",
        train_threads, train_threads == 1 ? "" : "s (a team)");
    std::printf(
        "peer = PyTorch 1.13 torch_unet_peer.py, one thread, measured on this machine (see the source)\n");
    std::printf("(wall = wall clock; cpu = this thread's CPU time, steadier when the machine is shared)\n");
    std::printf(
        "(heap/step, heap/eval = heap calls per training step and per denoising evaluation, steady "
        "state%s)\n",
        tdgr::bench::kCountsHeap ? "" : "; not counted without glibc");
    std::printf("%-8s %-28s %10s %10s %10s %10s %10s %10s %10s %9s %9s\n", "config", "layout", "params",
                "train/s", "(cpu)", "windows/s", "(cpu)", "peer tr/s", "peer win/s", "heap/step",
                "heap/eval");
    for (const Result& r : results) {
      std::printf("%-8s %-28s %10lld %10.2f %10.2f %10.0f %10.0f", r.name.c_str(), r.layout.c_str(), r.params,
                  r.train_steps_per_s, r.train_steps_per_cpu_s, r.windows_per_s, r.windows_per_cpu_s);
      if (r.peer_steps_per_s > 0)
        std::printf(" %10.1f %10.0f", r.peer_steps_per_s, r.peer_windows_per_s);
      else
        std::printf(" %10s %10s", "-", "-");
      std::printf(" %9.1f %9.1f\n", r.heap_per_step, r.heap_per_eval);
    }
  }
  if (sampling) print_sampling(sampling_rows, so);
  return 0;
}
