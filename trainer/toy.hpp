#pragma once
// `tdgr toy`: the paper's figure 1. A 2-D zig-zag path with three acute turns (about 11, 21 and 35
// degrees; the demonstrator slows down to 1/4 speed at each turn), observed in many demonstrations with
// independent Gaussian noise on every state, and three generative replays trained on the same states:
//   autoregressive (CRIL-like): a diffusion start-state generator + a dynamics MLP s_t -> s_{t+1}
//                               (absolute next state, MSE), rolled out for N-1 steps;
//   i.i.d. states (DGR):        an unconditional diffusion model over all states, N samples;
//   timestep-conditioned (t-DGR): a diffusion model conditioned on the trajectory timestep, one
//                               sample for each t = 0 .. N-1.
// Diffusion: the reference process (cosine schedule, T = 1000, epsilon, L1 loss, x0 clamped, full DDPM
// sampling) with small MLP denoisers; training is much shorter than the reference's (a few thousand
// steps at lr 1e-3, EMA over the second half) so the whole experiment runs in about a minute.
// Metrics, per replay of N points, averaged over `replays` replays:
//   path distance: mean distance of the generated points to the true (noise-free) path polyline;
//   time distance: mean |g_t - p(t)| over t (the time-indexed replays only);
//   uncovered:     share of true timesteps t with no generated point within `radius` of p(t);
//   longest gap:   the longest run of consecutive uncovered timesteps.
// Reference rows use real demonstration states in place of a generator (a perfect generator): N states
// drawn i.i.d. from all demonstrations, and one demonstration's own N states.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "trainer/json.hpp"

namespace tdgr {

struct ToyOptions {
  std::uint64_t seed = 0;
  int threads = 1;             // sampling threads (results do not depend on it)
  int timesteps = 81;          // N, path length
  int demos = 100;             // noisy demonstrations
  double noise = 0.025;        // demonstration noise sd per coordinate
  double radius = 0.06;        // coverage radius r: 2.4 noise sd (a state drawn at the right timestep
                               // lands within r with probability 0.94), 0.6 of the straight step length 0.1
  int replays = 5;             // replays per method for the metrics (the picture shows the first)
  int diffusion_steps = 3000;  // training steps of the DGR and t-DGR generators (batch 256)
  int start_steps = 1500;      // training steps of the CRIL start-state generator
  int dynamics_steps = 3000;   // training steps of the CRIL dynamics model (batch 256)
  int diffusion_T = 1000;
  bool l2 = false;  // L2 instead of the reference's L1 diffusion loss
};

struct ToyMethodResult {
  std::string key, label;
  double path_dist = 0, path_dist_sd = 0;
  double time_dist = -1, time_dist_sd = 0;  // -1: not time-indexed
  double uncovered = 0, uncovered_sd = 0;
  double longest_gap = 0;
  bool reference = false;                    // real data, not a generator
  std::vector<std::array<double, 2>> shown;  // replay 0, for the picture
};

struct ToyResult {
  std::vector<std::array<double, 2>> truth;                     // p(t), t = 0 .. N-1
  std::vector<std::vector<std::array<double, 2>>> demos_shown;  // a few demonstrations, for the picture
  std::vector<ToyMethodResult> methods;                         // CRIL, DGR, t-DGR, then the references
  double seconds = 0;
  json::Value to_json(const ToyOptions& opt) const;
};

// Runs the experiment; progress lines go to `log` (may be empty).
ToyResult run_toy_experiment(const ToyOptions& opt, const std::function<void(const std::string&)>& log = {});

// The figure: one panel per generator, each with the true path (dark to light = start to end), a few
// demonstrations, the generated points, and dashed circles of radius r at uncovered true timesteps.
std::string toy_svg(const ToyResult& r, const ToyOptions& opt);

}  // namespace tdgr
