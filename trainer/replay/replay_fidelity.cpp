#include "trainer/replay/replay_fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "tdgr/task.hpp"
#include "trainer/collect.hpp"
#include "trainer/replay/window_generator.hpp"
#include "trainer/stream.hpp"

namespace tdgr {

namespace {

// A channel varies in a task when its held-out spread exceeds this (raw units).
constexpr double kVaryingSd = 1e-3;

std::vector<int> task_trajectories(const Dataset& ds, int task, int limit) {
  const std::vector<int> ti = trajectory_task_indices(ds);
  std::vector<int> out;
  for (size_t i = 0; i < ti.size() && static_cast<int>(out.size()) < limit; ++i)
    if (ti[i] == task) out.push_back(static_cast<int>(i));
  return out;
}

WindowSet windows_at(const Dataset& ds, const std::vector<int>& trajs, const std::vector<int>& starts,
                     int horizon) {
  WindowSet all = make_windows(ds, trajs, horizon);  // every start of every trajectory, in order
  WindowSet w;
  w.horizon = horizon;
  w.resize(static_cast<Eigen::Index>(trajs.size() * starts.size()));
  Eigen::Index row = 0, base = 0;
  for (int t : trajs) {
    for (int j : starts) {
      w.x.row(row) = all.x.row(base + j);
      w.cond.row(row) = all.cond.row(base + j);
      w.start[static_cast<size_t>(row)] = j;
      w.task[static_cast<size_t>(row)] = all.task[static_cast<size_t>(base + j)];
      ++row;
    }
    base += std::max(1, ds.trajectories[static_cast<size_t>(t)].length - horizon + 1);
  }
  return w;
}

// Standard deviation of column `col` over the given rows.
double column_sd(const nn::Matrix<float>& x, Eigen::Index col, const std::vector<Eigen::Index>& rows) {
  if (rows.size() < 2) return 0;
  double m = 0;
  for (Eigen::Index r : rows) m += x(r, col);
  m /= static_cast<double>(rows.size());
  double v = 0;
  for (Eigen::Index r : rows) v += (x(r, col) - m) * (x(r, col) - m);
  return std::sqrt(v / static_cast<double>(rows.size()));
}

// Mean over rows of a of the RMS distance to the nearest row of b.
double mean_nearest(const nn::Matrix<float>& a, const nn::Matrix<float>& b) {
  if (a.rows() == 0 || b.rows() == 0) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXf an = a.rowwise().squaredNorm(), bn = b.rowwise().squaredNorm();
  const nn::Matrix<float> dot = a * b.transpose();
  double sum = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < b.rows(); ++j)
      best = std::min(best, static_cast<double>(an(i)) + bn(j) - 2.0 * dot(i, j));
    sum += std::sqrt(std::max(0.0, best) / static_cast<double>(a.cols()));
  }
  return sum / static_cast<double>(a.rows());
}

}  // namespace

FidelityProbe make_fidelity_probe(const Dataset& held_out, const Dataset& training, int task, int horizon,
                                  int trajectories, int stride) {
  FidelityProbe p;
  p.task = task;
  const std::vector<int> ho = task_trajectories(held_out, task, trajectories);
  const std::vector<int> tr = task_trajectories(training, task, static_cast<int>(ho.size()));
  if (ho.empty() || tr.empty())
    throw std::runtime_error("replay fidelity: no " + std::string(ho.empty() ? "held-out" : "training") +
                             " trajectory of task " + std::to_string(task));
  int shortest = std::numeric_limits<int>::max();
  for (int t : ho) shortest = std::min(shortest, held_out.trajectories[static_cast<size_t>(t)].length);
  for (int t : tr) shortest = std::min(shortest, training.trajectories[static_cast<size_t>(t)].length);
  std::vector<int> starts;
  for (int j = 0; j <= std::max(0, shortest - horizon); j += stride) starts.push_back(j);
  p.held_out = windows_at(held_out, ho, starts, horizon);
  // As many training windows as held-out ones: cycle the training trajectories if there are fewer.
  std::vector<int> tr_cycled;
  for (size_t i = 0; i < ho.size(); ++i) tr_cycled.push_back(tr[i % tr.size()]);
  p.training = windows_at(training, tr_cycled, starts, horizon);
  return p;
}

TaskFidelity measure_fidelity(const FidelityProbe& probe, const WindowSet& gen, bool timed) {
  const WindowSet& real = probe.held_out;
  if (gen.size() != real.size() || gen.horizon != real.horizon)
    throw std::invalid_argument(
        "measure_fidelity: the generated set must match the probe's size and horizon");
  TaskFidelity f;
  f.task = probe.task;
  f.windows = static_cast<int>(real.size());
  const int H = real.horizon;
  // Row groups whose spread is compared: one per start (timed) or the whole set.
  std::vector<std::vector<Eigen::Index>> groups;
  if (timed) {
    std::vector<double> starts = real.start;
    std::sort(starts.begin(), starts.end());
    starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
    for (double s : starts) {
      std::vector<Eigen::Index> g;
      for (Eigen::Index i = 0; i < real.size(); ++i)
        if (real.start[static_cast<size_t>(i)] == s) g.push_back(i);
      groups.push_back(g);
    }
  } else {
    groups.emplace_back();
    for (Eigen::Index i = 0; i < real.size(); ++i) groups.back().push_back(i);
  }
  std::vector<Eigen::Index> every;
  for (Eigen::Index i = 0; i < real.size(); ++i) every.push_back(i);
  double real_spread = 0, gen_spread = 0, w1_sum = 0;
  int varying = 0;
  for (int c = 0; c < kObsDim; ++c) {
    // Pooled over every frame of every window: does the channel vary in this task?
    std::vector<float> rv, gv;
    for (Eigen::Index i = 0; i < real.size(); ++i)
      for (int h = 0; h < H; ++h) {
        rv.push_back(real.x(i, c * H + h));
        gv.push_back(gen.x(i, c * H + h));
      }
    double m = 0, v = 0;
    for (float x : rv) m += x;
    m /= static_cast<double>(rv.size());
    for (float x : rv) v += (x - m) * (x - m);
    const double pooled_sd = std::sqrt(v / static_cast<double>(rv.size()));
    if (pooled_sd < kVaryingSd) continue;
    ++varying;
    std::sort(rv.begin(), rv.end());
    std::sort(gv.begin(), gv.end());
    double w1 = 0;
    for (size_t k = 0; k < rv.size(); ++k) w1 += std::abs(static_cast<double>(rv[k]) - gv[k]);
    w1_sum += w1 / static_cast<double>(rv.size()) / pooled_sd;
    for (const auto& g : groups)
      for (int h = 0; h < H; ++h) {
        real_spread += column_sd(real.x, c * H + h, g);
        gen_spread += column_sd(gen.x, c * H + h, g);
      }
  }
  f.spread_ratio = real_spread > 0 ? gen_spread / real_spread : 0;
  f.channel_distance = varying ? w1_sum / varying : 0;
  f.coverage = mean_nearest(real.x, gen.x);
  f.precision = mean_nearest(gen.x, real.x);
  f.coverage_floor = mean_nearest(real.x, probe.training.x);
  f.precision_floor = mean_nearest(probe.training.x, real.x);
  return f;
}

TaskFidelity generator_fidelity(WindowGenerator& gen, const FidelityProbe& probe,
                                const diffusion::SampleOptions& opt) {
  const WindowSet g = gen.sample(probe.held_out.task, probe.held_out.start, opt);
  return measure_fidelity(probe, g, gen.time_conditioned());
}

json::Value fidelity_to_json(const TaskFidelity& f) {
  json::Value v;
  v.set("windows", f.windows);
  v.set("spread_ratio", f.spread_ratio);
  v.set("coverage", f.coverage);
  v.set("coverage_floor", f.coverage_floor);
  v.set("precision", f.precision);
  v.set("precision_floor", f.precision_floor);
  v.set("channel_distance", f.channel_distance);
  return v;
}

TaskFidelity fidelity_from_json(const json::Value& v, int task) {
  auto number = [&](const char* key) {  // NaN is written as null
    const json::Value& x = v.at(key);
    return x.is_null() ? std::numeric_limits<double>::quiet_NaN() : x.as_double();
  };
  TaskFidelity f;
  f.task = task;
  f.windows = static_cast<int>(v.at("windows").as_int());
  f.spread_ratio = number("spread_ratio");
  f.coverage = number("coverage");
  f.coverage_floor = number("coverage_floor");
  f.precision = number("precision");
  f.precision_floor = number("precision_floor");
  f.channel_distance = number("channel_distance");
  return f;
}

std::string fidelity_summary(const std::vector<TaskFidelity>& tasks) {
  if (tasks.empty()) return "";
  double s = 0, c = 0, cf = 0, p = 0, pf = 0;
  for (const TaskFidelity& f : tasks) {
    s += f.spread_ratio;
    c += f.coverage;
    cf += f.coverage_floor;
    p += f.precision;
    pf += f.precision_floor;
  }
  const double n = static_cast<double>(tasks.size());
  char buf[160];
  std::snprintf(buf, sizeof buf, "spread %.2f cover %.4f/%.4f prec %.4f/%.4f", s / n, c / n, cf / n, p / n,
                pf / n);
  return buf;
}

Dataset collect_held_out(std::uint64_t data_seed, int per_task, int threads, ResetObs reset_obs) {
  CollectOptions co;
  co.reset_obs = reset_obs;
  co.per_task = per_task;
  co.seed = derive_seed(data_seed, "fidelity/held-out");
  co.threads = threads;
  return collect_demonstrations(co, nullptr);
}

}  // namespace tdgr
