// Environment speed per task on one core: env steps per second with the scripted expert acting, and
// the share of that time spent inside MuJoCo's own mj_step (measured with MuJoCo's timers), so the task
// code's overhead (action, mocap, observation, success, expert) is visible. Resets are timed apart. Where
// mj_step's time goes, by MuJoCo's stage timers: collision detection, making the constraints (with the
// projection), and the constraint solver; with the contacts and solver iterations per sub-step.
#include <mujoco/mujoco.h>

#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <utility>

#include "bench/bench_cli.hpp"
#include "tdgr/control_loop.hpp"
#include "tdgr/rng.hpp"
#include "tdgr/task_registry.hpp"

namespace {
using Clock = std::chrono::steady_clock;
mjtNum now_us() { return std::chrono::duration<mjtNum, std::micro>(Clock::now().time_since_epoch()).count(); }
// This thread's CPU time: on a shared machine it counts only the time the bench ran, where the wall clock
// also counts the time it waited for a core (the steps/s columns use the wall clock, as a robot loop would).
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}
}  // namespace

int main(int argc, char** argv) {
  int episodes = 50;
  bool contact_pairs = false;
  CLI::App app{"environment steps per second of every task, scripted expert acting", "tdgr_bench_env"};
  app.add_option("EPISODES", episodes, "episodes per task")->check(kPositive);
  app.add_flag(
      "--contacts", contact_pairs,
      "after each task, its contacts per sub-step by pair of geoms (where contact pruning would pay)");
  if (const int code = parse_bench_flags(app, argc, argv); code >= 0) return code;
  mjcb_time = now_us;
  std::printf("env steps/s on one core, scripted expert acting, %d episodes per task\n", episodes);
  std::printf("%-18s %10s %10s %11s %11s %10s %9s %9s %9s %8s %6s %6s\n", "task", "steps/s", "cpu st/s",
              "us/step", "mj_step us", "overhead", "reset ms", "collide", "make", "solver", "ncon", "iters");
  double all_steps = 0, all_env_us = 0, all_mj_us = 0, all_cpu_us = 0;
  double sum_rate = 0, sum_cpu_rate = 0;  // for the mean over tasks of each task's rate
  for (int i = 0; i < tdgr::task_count(); ++i) {
    const tdgr::TaskEntry& e = tdgr::task_entry(i);
    tdgr::Status s;
    auto task = e.create(e.info, &s);
    if (!task) {
      std::fprintf(stderr, "bench_env: %s\n", s.what());
      return 1;
    }
    tdgr::ExpertController expert(e.expert);
    double env_us = 0, cpu_us = 0, mj_us = 0, reset_us = 0;
    double stage_us[3] = {0, 0, 0};  // collision, make + project, constraint solver
    double contacts = 0, iterations = 0;
    long steps = 0;
    double a[tdgr::kActionDim];
    std::map<std::pair<int, int>, long>
        pair_count;  // geom pair -> contacts seen (last sub-step of each step)
    for (int ep = 0; ep < episodes; ++ep) {
      const auto r0 = Clock::now();
      task->reset(tdgr::derive_seed(99, ep));
      reset_us += std::chrono::duration<double, std::micro>(Clock::now() - r0).count();
      const mjData* d = task->data();
      const double mj_before = d->timer[mjTIMER_STEP].duration;
      const double stage_before[3] = {
          d->timer[mjTIMER_POS_COLLISION].duration,
          d->timer[mjTIMER_POS_MAKE].duration + d->timer[mjTIMER_POS_PROJECT].duration,
          d->timer[mjTIMER_CONSTRAINT].duration};
      const auto t0 = Clock::now();
      const double c0 = thread_cpu_us();
      for (int t = 0; t < 200; ++t) {  // the whole horizon: post-success steps cost the same
        expert.act(*task, a);
        task->step(a);
        contacts += d->ncon;  // of the env step's last sub-step
        if (contact_pairs)
          for (int c = 0; c < d->ncon; ++c) ++pair_count[{d->contact[c].geom1, d->contact[c].geom2}];
        iterations += d->solver_iter;
      }
      cpu_us += thread_cpu_us() - c0;
      env_us += std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
      mj_us += d->timer[mjTIMER_STEP].duration - mj_before;
      stage_us[0] += d->timer[mjTIMER_POS_COLLISION].duration - stage_before[0];
      stage_us[1] +=
          d->timer[mjTIMER_POS_MAKE].duration + d->timer[mjTIMER_POS_PROJECT].duration - stage_before[1];
      stage_us[2] += d->timer[mjTIMER_CONSTRAINT].duration - stage_before[2];
      steps += 200;
    }
    all_steps += steps, all_env_us += env_us, all_mj_us += mj_us, all_cpu_us += cpu_us;
    sum_rate += steps / env_us * 1e6, sum_cpu_rate += steps / cpu_us * 1e6;
    std::printf("%-18s %10.0f %10.0f %11.2f %11.2f %9.1f%% %9.2f %8.1f%% %8.1f%% %7.1f%% %6.1f %6.2f\n",
                e.info.name, steps / env_us * 1e6, steps / cpu_us * 1e6, env_us / steps, mj_us / steps,
                100.0 * (env_us - mj_us) / env_us, reset_us / episodes / 1e3, 100.0 * stage_us[0] / mj_us,
                100.0 * stage_us[1] / mj_us, 100.0 * stage_us[2] / mj_us, contacts / steps,
                iterations / steps);
    for (const auto& [pair, count] : pair_count) {
      const mjModel* m = task->model();
      const char* g1 = mj_id2name(m, mjOBJ_GEOM, pair.first);
      const char* g2 = mj_id2name(m, mjOBJ_GEOM, pair.second);
      std::printf("    %-20s %-20s %6.2f contacts a sub-step\n", g1 ? g1 : "(unnamed)", g2 ? g2 : "(unnamed)",
                  static_cast<double>(count) / steps);
    }
  }
  std::printf("%-18s %10.0f %10.0f %11.2f %11.2f %9.1f%%\n", "all", all_steps / all_env_us * 1e6,
              all_steps / all_cpu_us * 1e6, all_env_us / all_steps, all_mj_us / all_steps,
              100.0 * (all_env_us - all_mj_us) / all_env_us);
  const int n = tdgr::task_count();
  std::printf("%-18s %10.0f %10.0f\n", "mean of tasks", sum_rate / n, sum_cpu_rate / n);
  std::printf(
      "(all = every task's steps over their total time; mean of tasks = the mean of the ten rates; cpu st/s "
      "=\n"
      " steps per second of this thread's CPU time, which a loaded machine inflates less than the wall "
      "clock;\n"
      " mj_step us = time inside the 5 mj_step calls of one env step; overhead = the rest; collide, make\n"
      " and solver: shares of mj_step's time; ncon and iters: contacts and solver iterations of a "
      "sub-step)\n");
  return 0;
}
