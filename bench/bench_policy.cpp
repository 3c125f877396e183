// Policy inference for one observation (the control loop's case): the runtime's mlp_forward on an
// exported policy of the paper's learner (49 -> 512 x 4 -> 4, 815,620 parameters, weights used in place
// from a 64-byte aligned file buffer). Each call is timed on its own; the table gives the median, p99,
// p99.9 and max per call:
//   hot    calls back to back: the weights stay in the caches
//   cold   the weights are flushed from every cache level (clflush) before each call, so they come from
//          DRAM (a control loop that does a lot of other work between steps)
// against the memory-bandwidth floor of the weight bytes one call must read (measured here: one thread
// summing a buffer of the weights' size repeatedly, in cache; and a 512 MiB buffer once, from DRAM), and,
// with --torch, against PyTorch's batch-1 forward of the same network on this machine
// (../shared/bench/torch_peer.sh torch_mlp_peer.py --threads 1: its median; it reports no p99).
// usage: tdgr_bench_policy [--calls N] [--torch] [--peer PATH]      Never run by CI.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "bench/bench_cli.hpp"
#include "tdgr/checksum.hpp"
#include "tdgr/policy_model.hpp"
#include "tdgr/rng.hpp"
#include "trainer/export.hpp"
#include "trainer/learner.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Stats {
  double p50, p99, p999, max;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto q = [&](double p) {
    const std::size_t k = static_cast<std::size_t>(std::ceil(p * v.size())) - 1;
    return v[std::min(k, v.size() - 1)];
  };
  return {q(0.5), q(0.99), q(0.999), v.back()};
}

// Best-of-5 single-thread read bandwidth (bytes/s) over a buffer of n bytes, read `reps` times per trial
// with Eigen's vectorised sum (the same SIMD loads as the forward's products).
double read_bandwidth(std::size_t n, int reps) {
  Eigen::VectorXf buf = Eigen::VectorXf::Ones(static_cast<Eigen::Index>(n / sizeof(float)));
  volatile float sink = 0;
  double best = 0;
  for (int trial = 0; trial < 5; ++trial) {
    const auto t0 = Clock::now();
    for (int r = 0; r < reps; ++r) sink = sink + buf.sum();
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    best = std::max(best, double(n) * reps / s);
  }
  return best;
}

// Evicts [p, p + n) from every cache level.
void flush(const void* p, std::size_t n) {
#if defined(__x86_64__)
  const char* c = static_cast<const char*>(p);
  for (std::size_t i = 0; i < n; i += 64) _mm_clflush(c + i);
  _mm_mfence();
#else
  static std::vector<char> evict(512u << 20);
  std::memset(evict.data(), static_cast<int>(n), evict.size());
  (void)p;
#endif
}

double torch_batch1_us(const std::string& peer) {
  const std::string cmd = peer + " torch_mlp_peer.py --threads 1 --steps 1000 2>/dev/null";
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  char line[4096];
  double us = -1;
  while (std::fgets(line, sizeof line, p))
    if (const char* k = std::strstr(line, "\"fwd_b1_us\": ")) us = std::atof(k + 13);
  pclose(p);
  return us;
}

}  // namespace

int main(int argc, char** argv) {
  long calls = 20000;
  bool torch = false;
  std::string peer = "../shared/bench/torch_peer.sh";
  CLI::App app{"policy forward latency, batch 1, beside the PyTorch peer", "tdgr_bench_policy"};
  app.add_option("--calls", calls, "forward calls per measure")->check(kPositive);
  app.add_flag("--torch", torch, "run the PyTorch peer beside it");
  CLI::Option* peer_flag = app.add_option("--peer", peer, "the peer's launcher (implies --torch)");
  if (const int code = parse_bench_flags(app, argc, argv); code >= 0) return code;
  if (peer_flag->count()) torch = true;
  tdgr::LearnerConfig lc;
  tdgr::Learner learner(lc, 1);
  const std::string bytes = tdgr::policy_file_bytes(learner.view(), tdgr::PolicyProvenance{});
  void* buffer = std::aligned_alloc(64, (bytes.size() + 63) / 64 * 64);
  std::memcpy(buffer, bytes.data(), bytes.size());
  tdgr::PolicyModel model;
  const tdgr::Status s = tdgr::load_policy(buffer, bytes.size(), &model);
  if (!s) {
    std::fprintf(stderr, "bench_policy: %s\n", s.what());
    return 1;
  }
  // The same network exported with int8 weights (tdgr export --int8): a quarter of the bytes.
  const std::string int8_bytes = tdgr::policy_file_bytes(learner.view(), tdgr::PolicyProvenance{}, {}, true);
  void* int8_buffer = std::aligned_alloc(64, (int8_bytes.size() + 63) / 64 * 64);
  std::memcpy(int8_buffer, int8_bytes.data(), int8_bytes.size());
  tdgr::PolicyModel int8_model;
  if (const tdgr::Status s8 = tdgr::load_policy(int8_buffer, int8_bytes.size(), &int8_model); !s8) {
    std::fprintf(stderr, "bench_policy: int8: %s\n", s8.what());
    return 1;
  }
  std::vector<float> int8_scratch(int8_model.mlp.scratch_floats());
  std::vector<float> scratch(model.mlp.scratch_floats()), out(4);
  constexpr int kInputs = 1024;
  std::vector<float> inputs(static_cast<std::size_t>(kInputs) * 49);
  tdgr::Rng rng(3);
  for (int i = 0; i < kInputs; ++i)
    for (int c = 0; c < 49; ++c)
      inputs[static_cast<std::size_t>(i) * 49 + c] =
          c < 39 ? static_cast<float>(rng.uniform(-1, 1)) : (c - 39 == i % 10);

  // PackNet's case: the same network under ownership masks (ten stages, a task acting with five of them).
  std::vector<std::vector<std::uint8_t>> owners;
  tdgr::MlpView masked = model.mlp;
  for (int l = 0; l < masked.num_layers; ++l) {
    const tdgr::DenseLayerView& d = masked.layers[l];
    owners.emplace_back(static_cast<std::size_t>(d.in) * d.out);
    for (std::size_t j = 0; j < owners.back().size(); ++j)
      owners.back()[j] = static_cast<std::uint8_t>(j % 10);
    masked.layers[l].owner = owners.back().data();
  }
  auto run_masked = [&](long n) {
    std::vector<double> us;
    for (long i = 0; i < n; ++i) {
      const auto t0 = Clock::now();
      tdgr::mlp_forward(masked, &inputs[static_cast<std::size_t>(i % kInputs) * 49], out.data(),
                        scratch.data(), 4);
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
    return us;
  };

  auto run_int8 = [&](long n) {
    std::vector<double> us;
    for (long i = 0; i < n; ++i) {
      const auto t0 = Clock::now();
      tdgr::mlp_forward(int8_model.mlp, &inputs[static_cast<std::size_t>(i % kInputs) * 49], out.data(),
                        int8_scratch.data());
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
    return us;
  };

  auto run = [&](long n, bool cold) {
    std::vector<double> us;
    us.reserve(static_cast<std::size_t>(n));
    for (long i = 0; i < n; ++i) {
      if (cold)
        for (int l = 0; l < model.mlp.num_layers; ++l) {
          const tdgr::DenseLayerView& d = model.mlp.layers[l];
          flush(d.weight, sizeof(float) * static_cast<std::size_t>(d.in) * d.out);
          flush(d.bias, sizeof(float) * static_cast<std::size_t>(d.out));
        }
      const auto t0 = Clock::now();
      tdgr::mlp_forward(model.mlp, &inputs[static_cast<std::size_t>(i % kInputs) * 49], out.data(),
                        scratch.data());
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
    return us;
  };
  run(2000, false);  // warm-up
  const Stats hot = stats(run(calls, false));
  const Stats cold = stats(run(std::max(200l, calls / 50), true));
  run_masked(200);
  const Stats hot_masked = stats(run_masked(std::max(200l, calls / 4)));
  run_int8(2000);
  const Stats hot_int8 = stats(run_int8(calls));

  const double weight_bytes = static_cast<double>(model.weight_bytes);
  const double bw_cache = read_bandwidth(model.weight_bytes, 200);
  const double bw_dram = read_bandwidth(512u << 20, 1);
  const double floor_cache_us = weight_bytes / bw_cache * 1e6, floor_dram_us = weight_bytes / bw_dram * 1e6;
  const double flops = 2.0 * static_cast<double>(model.num_params);

  std::printf("policy inference, batch 1, one thread: %lld parameters, %.0f weight bytes (file %zu bytes)\n",
              model.num_params, weight_bytes, model.file_bytes);
  std::printf(
      "read bandwidth, one thread: %.1f GB/s over a weights-sized buffer (in cache), %.1f GB/s from DRAM\n",
      bw_cache / 1e9, bw_dram / 1e9);
  std::printf("\n%-22s %9s %9s %9s %9s %11s %9s\n", "case", "p50 us", "p99 us", "p99.9 us", "max us",
              "floor us", "p50/floor");
  std::printf("%-22s %9.1f %9.1f %9.1f %9.1f %11.1f %8.2fx\n", "hot (back to back)", hot.p50, hot.p99,
              hot.p999, hot.max, floor_cache_us, hot.p50 / floor_cache_us);
  std::printf("%-22s %9.1f %9.1f %9.1f %9.1f %11.1f %8.2fx\n", "hot, PackNet masks", hot_masked.p50,
              hot_masked.p99, hot_masked.p999, hot_masked.max, floor_cache_us * 1.25,
              hot_masked.p50 / (floor_cache_us * 1.25));
  const double floor_int8_us = static_cast<double>(int8_model.weight_bytes) / bw_cache * 1e6;
  std::printf("%-22s %9.1f %9.1f %9.1f %9.1f %11.1f %8.2fx\n", "hot, int8 weights", hot_int8.p50,
              hot_int8.p99, hot_int8.p999, hot_int8.max, floor_int8_us, hot_int8.p50 / floor_int8_us);
  std::printf("%-22s %9.1f %9.1f %9.1f %9.1f %11.1f %8.2fx\n", "cold (weights flushed)", cold.p50, cold.p99,
              cold.p999, cold.max, floor_dram_us, cold.p50 / floor_dram_us);
  std::printf(
      "(%ld hot calls, %ld cold; floor = weight bytes (and with masks one byte more a weight; int8: %zu "
      "bytes, file %zu) / read bandwidth; hot p50 = %.1f GFLOP/s)\n",
      calls, std::max(200l, calls / 50), int8_model.weight_bytes, int8_model.file_bytes,
      flops / (hot.p50 * 1e3));
  // What the file's integrity check costs at load (start-up only, never in the loop): the whole load
  // (checksum, FlatBuffers verification, every shape and finiteness check) against the checksum alone.
  auto median_ms = [&](const std::function<void()>& f) {
    std::vector<double> ms;
    for (int i = 0; i < 21; ++i) {
      const auto t0 = Clock::now();
      f();
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
  };
  tdgr::PolicyModel reloaded;
  volatile std::uint32_t crc_sink = 0;
  const double load_ms = median_ms([&] { (void)tdgr::load_policy(buffer, bytes.size(), &reloaded); });
  const double crc_ms = median_ms([&] { crc_sink = tdgr::crc32c(buffer, bytes.size()); });
  (void)crc_sink;
  std::printf(
      "\nload (verify) of the %zu-byte file, median of 21: %.2f ms in all, of which the CRC-32C checksum "
      "%.2f ms (%.2f GB/s, %.0f %% of the load)\n",
      bytes.size(), load_ms, crc_ms, static_cast<double>(bytes.size()) / (crc_ms * 1e6),
      100.0 * crc_ms / load_ms);
  if (torch) {
    const double t = torch_batch1_us(peer);
    if (t > 0)
      std::printf(
          "\nPyTorch batch-1 forward (same network, 1 thread, hot, median): %.1f us; tdgr hot p50 is %.2fx "
          "faster\n",
          t, t / hot.p50);
    else
      std::printf("\nPyTorch peer failed (%s)\n", peer.c_str());
  }
  std::free(buffer);
  std::free(int8_buffer);
  return 0;
}
