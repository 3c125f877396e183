// Environment speed per task on one core: env steps per second with the scripted expert acting, and
// the share of that time spent inside MuJoCo's own mj_step (measured with MuJoCo's timers), so the task
// code's overhead (action, mocap, observation, success, expert) is visible. Resets are timed apart. Where
// mj_step's time goes, by MuJoCo's stage timers: collision detection, making the constraints (with the
// projection), and the constraint solver; with the contacts and solver iterations per sub-step.
#include <mujoco/mujoco.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "bench/bench_cli.hpp"
#include "tdgr/control_loop.hpp"
#include "tdgr/rng.hpp"
#include "tdgr/task_registry.hpp"

namespace {
using Clock = std::chrono::steady_clock;
mjtNum now_us() { return std::chrono::duration<mjtNum, std::micro>(Clock::now().time_since_epoch()).count(); }
}  // namespace

int main(int argc, char** argv) {
  int episodes = 50;
  CLI::App app{"environment steps per second of every task, scripted expert acting", "tdgr_bench_env"};
  app.add_option("EPISODES", episodes, "episodes per task")->check(kPositive);
  if (const int code = parse_bench_flags(app, argc, argv); code >= 0) return code;
  mjcb_time = now_us;
  std::printf("env steps/s on one core, scripted expert acting, %d episodes per task\n", episodes);
  std::printf("%-18s %10s %11s %11s %10s %9s %9s %9s %8s %6s %6s\n", "task", "steps/s", "us/step",
              "mj_step us", "overhead", "reset ms", "collide", "make", "solver", "ncon", "iters");
  double all_steps = 0, all_env_us = 0, all_mj_us = 0;
  for (int i = 0; i < tdgr::task_count(); ++i) {
    const tdgr::TaskEntry& e = tdgr::task_entry(i);
    tdgr::Status s;
    auto task = e.create(e.info, &s);
    if (!task) {
      std::fprintf(stderr, "bench_env: %s\n", s.what());
      return 1;
    }
    tdgr::ExpertController expert(e.expert);
    double env_us = 0, mj_us = 0, reset_us = 0;
    double stage_us[3] = {0, 0, 0};  // collision, make + project, constraint solver
    double contacts = 0, iterations = 0;
    long steps = 0;
    double a[tdgr::kActionDim];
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
      for (int t = 0; t < 200; ++t) {  // the whole horizon: post-success steps cost the same
        expert.act(*task, a);
        task->step(a);
        contacts += d->ncon;  // of the env step's last sub-step
        iterations += d->solver_iter;
      }
      env_us += std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
      mj_us += d->timer[mjTIMER_STEP].duration - mj_before;
      stage_us[0] += d->timer[mjTIMER_POS_COLLISION].duration - stage_before[0];
      stage_us[1] +=
          d->timer[mjTIMER_POS_MAKE].duration + d->timer[mjTIMER_POS_PROJECT].duration - stage_before[1];
      stage_us[2] += d->timer[mjTIMER_CONSTRAINT].duration - stage_before[2];
      steps += 200;
    }
    all_steps += steps, all_env_us += env_us, all_mj_us += mj_us;
    std::printf("%-18s %10.0f %11.2f %11.2f %9.1f%% %9.2f %8.1f%% %8.1f%% %7.1f%% %6.1f %6.2f\n", e.info.name,
                steps / env_us * 1e6, env_us / steps, mj_us / steps, 100.0 * (env_us - mj_us) / env_us,
                reset_us / episodes / 1e3, 100.0 * stage_us[0] / mj_us, 100.0 * stage_us[1] / mj_us,
                100.0 * stage_us[2] / mj_us, contacts / steps, iterations / steps);
  }
  std::printf("%-18s %10.0f %11.2f %11.2f %9.1f%%\n", "all", all_steps / all_env_us * 1e6,
              all_env_us / all_steps, all_mj_us / all_steps, 100.0 * (all_env_us - all_mj_us) / all_env_us);
  std::printf(
      "(mj_step us = time inside the 5 mj_step calls of one env step; overhead = the rest; collide, make\n"
      " and solver: shares of mj_step's time; ncon and iters: contacts and solver iterations of a "
      "sub-step)\n");
  return 0;
}
