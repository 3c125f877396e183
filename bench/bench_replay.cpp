// How good is replay for behavioural cloning? For one task: a teacher learner trained on the real
// demonstrations labels states that the t-DGR (or DGR) generator produces after N training steps, a fresh
// student learns only from them, and both are evaluated in the simulator. The student's success against
// the teacher's is the replay's fidelity where it matters; the table shows it as the generator trains,
// with the sampler's cost. Also the generator's average loss on the real windows.
// Beside them, the replay-fidelity measures (replay/replay_fidelity.hpp) against held-out expert
// trajectories: spread ratio, coverage and precision with their real-data floors.
// usage: tdgr_bench_replay --data FILE [--task push-wall[,push,...]] [--steps 4000,8000,16000] [--lr 6e-4]
//          [--unet small] [--dgr] [--prediction x0|epsilon|v] [--window-norm task|none]
//          [--samplers ddim:50] [--epochs 30] [--episodes 50] [--ratio 1]
//   --prediction: the generator's target (x0, the default presets'; epsilon, the reference's; v)
//   --window-norm: task (standardise per task and channel, the default presets') | none (raw states)
//   --ratio: generated states per real state (1: as many as the real data)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_cli.hpp"
#include "tdgr/task_registry.hpp"
#include "trainer/dataset.hpp"
#include "trainer/evaluate.hpp"
#include "trainer/learner.hpp"
#include "trainer/methods/replay_common.hpp"
#include "trainer/replay/replay_fidelity.hpp"
#include "trainer/replay/replay_plan.hpp"
#include "trainer/replay/window_generator.hpp"
#include "trainer/samples.hpp"
#include "trainer/stream.hpp"
#include "trainer/train_loop.hpp"

using namespace tdgr;

namespace {
std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double evaluate_rate(Learner& l, int task, int episodes) {
  Evaluator ev(2);
  EvalOptions eo;
  eo.episodes = episodes;
  eo.seed = 7;
  return ev.evaluate(l.view(), {task}, eo).front().rate();
}
}  // namespace

int main(int argc, char** argv) {
  std::string data_path, task_name = "push-wall", steps_arg = "4000,8000,16000", unet = "small",
                         samplers_arg = "ddim:50", prediction = "x0", window_norm = "task", spread = "free";
  double lr = 6e-4, ratio = 1.0;
  int epochs = 30, episodes = 50;
  bool dgr = false;
  CLI::App app{
      "a window generator trained from scratch on one task: replay fidelity and a replay-only "
      "student's success at each step count",
      "tdgr_bench_replay"};
  app.add_option("--data", data_path, "demonstrations (.tdgrd)")->required();
  app.add_option("--task", task_name, "tasks, comma-separated");
  app.add_option("--steps", steps_arg, "generator steps to measure at, comma-separated");
  app.add_option("--lr", lr, "generator learning rate")->check(kPositive);
  app.add_option("--unet", unet, "U-net layout");
  app.add_flag("--dgr", dgr, "no trajectory-time conditioning (DGR)");
  app.add_option("--samplers", samplers_arg, "samplers, comma-separated: ddpm, ddim:K");
  app.add_option("--epochs", epochs, "student epochs")->check(kPositive);
  app.add_option("--episodes", episodes, "evaluation episodes")->check(kPositive);
  app.add_option("--ratio", ratio, "generated states per real one")->check(kPositive);
  app.add_option("--prediction", prediction, "epsilon | x0 | v");
  app.add_option("--window-norm", window_norm, "task | none");
  // free by default: the generator's own samples, as every table made before the option
  app.add_option("--replay-spread", spread, "anchor | free (replay/spread_anchor.hpp)");
  if (const int code = parse_bench_flags(app, argc, argv); code >= 0) return code;
  try {
    const Dataset ds = load_dataset(data_path);
    if (window_norm != "task" && window_norm != "none")
      throw std::runtime_error("--window-norm: expected task or none, found '" + window_norm + "'");
    const bool anchor = parse_choice<ReplaySpread>(spread) == ReplaySpread::Anchor;
    const Dataset held_out = collect_held_out(1, kFidelityHeldOutPerTask, 2);
    for (const std::string& name : split(task_name)) {
      const TaskEntry* entry = find_task(name);
      if (!entry) throw std::runtime_error("--task: unknown task '" + name + "'");
      const int task = entry->info.index;
      std::vector<int> trajs;
      const std::vector<int> ti = trajectory_task_indices(ds);
      for (size_t i = 0; i < ti.size(); ++i)
        if (ti[i] == task) trajs.push_back(static_cast<int>(i));
      const SampleSet real = make_samples(ds, trajs);

      LearnerConfig lc;
      Learner teacher(lc, 1);
      double t0 = now();
      train_epochs(teacher, real, epochs, 32, 11);
      const double teacher_rate = evaluate_rate(teacher, task, episodes);
      std::printf(
          "replay fidelity: %s, %zu real trajectories, %lld real pairs; teacher (%d epochs, %.0f s) %.0f%%\n",
          name.c_str(), trajs.size(), static_cast<long long>(real.size()), epochs, now() - t0,
          100 * teacher_rate);
      std::printf(
          "generator: %s U-net %s, %s prediction, windows %s, spread %s, lr %g, batch 32; students learn "
          "%.1f generated "
          "states per real pair, labelled by the teacher, for %d epochs; %d evaluation episodes\n",
          dgr ? "DGR" : "t-DGR", unet.c_str(), prediction.c_str(),
          window_norm == "task" ? "standardised" : "raw", spread.c_str(), lr, ratio, epochs, episodes);
      std::printf("%8s %10s %9s %12s %10s %8s %15s %15s %8s %10s %9s\n", "steps", "gen loss", "sampler",
                  "evals/win", "sample s", "spread", "cover (floor)", "prec (floor)", "ch dist", "student %",
                  "teacher %");

      GeneratorTraining gt;
      gt.lr = lr;
      gt.diffusion.prediction = parse_choice<Prediction>(prediction);
      gt.standardize = window_norm == "task";
      gt.anchor_spread = anchor;
      if (gt.standardize) gt.diffusion.clip_range = kStandardizedClipRange;
      WindowGenerator gen = make_unet_generator(unet, 16, !dgr, gt, 3);
      gen.record_real(ds, trajs);
      const WindowSet windows = make_windows(ds, trajs, 16);
      const WindowSet probe = select_task_windows(windows, task, 256);
      const FidelityProbe fprobe = make_fidelity_probe(held_out, ds, task, 16);
      const int L = gen.max_length(task);
      const long long want = static_cast<long long>(ratio * real.size());
      long done = 0;
      for (const std::string& s : split(steps_arg)) {
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
          throw std::runtime_error("--steps: expected whole numbers, found '" + s + "'");
        const long target = std::stol(s);
        if (target > done) gen.train(windows, target - done, 100 + done, nullptr);
        done = std::max(done, target);
        const double loss = gen.average_loss(probe, 5, 2);
        for (const std::string& sp : split(samplers_arg)) {
          diffusion::SampleOptions so;
          if (sp == "ddpm") {
            so.sampler = diffusion::Sampler::DDPM;
          } else if (sp.rfind("ddim:", 0) == 0 && sp.size() > 5 &&
                     sp.find_first_not_of("0123456789", 5) == std::string::npos) {
            so.sampler = diffusion::Sampler::DDIM;
            so.ddim_steps = std::stoi(sp.substr(5));
          } else {
            throw std::runtime_error("--samplers: expected ddpm or ddim:K, found '" + sp + "'");
          }
          so.threads = 2;
          so.seed = 17;
          so.seed = 19;
          const TaskFidelity fid = generator_fidelity(gen, fprobe, so);
          so.seed = 17;
          const ReplayPlan plan = plan_replay(gen, {task}, want);
          const double ts = now();
          const WindowSet g = gen.sample(plan.tasks, plan.starts, so);
          const double sample_s = now() - ts;
          const nn::Matrix<float> inputs = planned_inputs(g, plan);
          const Eigen::Index n = inputs.rows();
          if (std::getenv("TDGR_REPLAY_STATS")) {
            // per-channel mean and sd, real vs generated, at a few trajectory timesteps
            const SampleSet& r = real;
            for (int c : {0, 1, 2, 3, 4, 5, 6, 36, 37, 38}) {
              double rm = 0, rs = 0, gm = 0, gs = 0;
              for (Eigen::Index i = 0; i < r.size(); ++i) rm += r.inputs(i, c) / r.size();
              for (Eigen::Index i = 0; i < r.size(); ++i) rs += std::pow(r.inputs(i, c) - rm, 2) / r.size();
              for (Eigen::Index i = 0; i < n; ++i) gm += inputs(i, c) / n;
              for (Eigen::Index i = 0; i < n; ++i) gs += std::pow(inputs(i, c) - gm, 2) / n;
              std::printf("   channel %2d: real %.4f +- %.4f   generated %.4f +- %.4f\n", c, rm,
                          std::sqrt(rs), gm, std::sqrt(gs));
            }
            // the first generated trajectory's hand x over time against the first real one
            std::printf("   hand x, t = 0..%d step 8: real", L - 1);
            for (int t = 0; t < ds.trajectories[trajs[0]].length; t += 8)
              std::printf(" %.3f", ds.trajectories[trajs[0]].observations[t * kObsDim]);
            std::printf("\n                         gen ");
            for (int t = 0; t < L; t += 8) std::printf(" %.3f", inputs(t, 0));
            std::printf("\n");
          }
          SampleSet gen_set;
          gen_set.inputs = inputs;
          teacher.predict(gen_set.inputs, gen_set.targets);
          Learner student(lc, 2);
          train_epochs(student, gen_set, epochs, 32, 12);
          const double student_rate = evaluate_rate(student, task, episodes);
          char cover[32], prec[32];
          std::snprintf(cover, sizeof cover, "%.4f (%.4f)", fid.coverage, fid.coverage_floor);
          std::snprintf(prec, sizeof prec, "%.4f (%.4f)", fid.precision, fid.precision_floor);
          std::printf("%8ld %10.4f %9s %12d %10.1f %8.2f %15s %15s %8.3f %10.0f %9.0f\n", done, loss,
                      sp.c_str(), so.sampler == diffusion::Sampler::DDPM ? 1000 : so.ddim_steps, sample_s,
                      fid.spread_ratio, cover, prec, fid.channel_distance, 100 * student_rate,
                      100 * teacher_rate);
          std::fflush(stdout);
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tdgr_bench_replay: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
