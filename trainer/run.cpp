#include "trainer/run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "runtime/process_memory.hpp"
#include "runtime/task_registry.hpp"
#include "trainer/atomic_file.hpp"
#include "trainer/build_info.hpp"
#include "trainer/checkpoint.hpp"
#include "trainer/collect.hpp"
#include "trainer/evaluate.hpp"
#include "trainer/export.hpp"
#include "trainer/figures.hpp"
#include "trainer/methods/method.hpp"
#include "trainer/methods/method_registry.hpp"
#include "trainer/methods/replay_common.hpp"
#include "trainer/metrics.hpp"
#include "trainer/progress.hpp"
#include "trainer/replay/replay_budget.hpp"
#include "trainer/replay/replay_fidelity.hpp"
#include "trainer/run_eta.hpp"
#include "trainer/run_folder.hpp"

namespace fs = std::filesystem;

namespace tdgr {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Dataset obtain_data(RunConfig& cfg, const RunFolder& folder, ProgressLog& log) {
  std::string path = cfg.data_path;
  if (path.empty()) {
    path = folder.demos_path();
    if (!fs::exists(path)) {
      log.status("collecting " + std::to_string(cfg.demos_per_task) + " expert demonstrations per task");
      CollectOptions co;
      co.per_task = cfg.demos_per_task;
      co.seed = cfg.data_seed;
      co.threads = cfg.threads;
      save_dataset(path, collect_demonstrations(co, nullptr));
      json::Value f;
      f.set("file", path);
      log.record(0, "collect", f);
    }
    cfg.data_path = path;
  }
  const std::string bytes = read_file(path);
  const std::string checksum = fnv1a64_hex(bytes);
  if (!cfg.data_checksum.empty() && cfg.data_checksum != checksum)
    throw std::runtime_error(path + ": the dataset changed since the run started (checksum " + checksum +
                             ", config.json has " + cfg.data_checksum + ")");
  cfg.data_checksum = checksum;
  return parse_dataset(bytes, path);
}

// What each stage will do, for the time-left estimate.
std::vector<StageWork> stage_work(const RunConfig& cfg, const Method& method,
                                  const std::vector<Stage>& stages, const Dataset& data) {
  std::vector<StageWork> work;
  for (size_t s = 0; s < stages.size(); ++s) {
    long long pairs = 0;
    for (int t : stages[s].trajectories) pairs += data.trajectories[static_cast<size_t>(t)].length;
    StageWork w;
    const bool replays = uses_generator(cfg.method) && s > 0;
    if (replays) w.replay_states = static_cast<double>(replay_samples(cfg.replay_ratio, pairs));
    const int epochs = method.learner_epochs(cfg, static_cast<int>(s));
    w.learner_samples = static_cast<double>(pairs + w.replay_states) * epochs;
    if (uses_generator(cfg.method) && cfg.replay_source == "generator")
      w.generator_steps = static_cast<double>(stage_generator_steps(cfg, static_cast<int>(s)));
    w.eval_episodes = static_cast<double>(cfg.eval_episodes) *
                      static_cast<double>(method.eval_tasks(stages, static_cast<int>(s)).size());
    // the oracle's replay is a copy, not a sampler: no replay time to speak of
    if (cfg.replay_source == "oracle") w.replay_states = 0;
    work.push_back(w);
  }
  return work;
}

}  // namespace

std::vector<double> load_reference_success(const std::string& run_dir) {
  const json::Value m = json::parse_file(RunFolder(run_dir).metrics_path());
  const MethodInfo* method = find_method_info(m.at("method").as_string());
  if (!method || !method->single_task)
    throw std::runtime_error(run_dir + "/metrics.json: method: expected a 'single' reference run, found '" +
                             m.at("method").as_string() + "'");
  if (!m.at("complete").as_bool())
    throw std::runtime_error(run_dir + "/metrics.json: the reference run is not complete");
  std::vector<double> ref;
  const json::Value& per = m.at("per_task");
  for (int i = 0; i < kNumTasks; ++i) ref.push_back(per.at(task_entry(i).info.name).at("final").as_double());
  return ref;
}

json::Value run_training(RunConfig cfg, const RunOptions& opt) {
  if (opt.out_dir.empty()) throw std::runtime_error("--out: a run directory is required");
  const RunFolder folder(opt.out_dir);
  CheckpointData resume_from;
  std::string resume_path;
  json::Value saved_metrics;
  if (opt.resume) {
    if (!folder.newest_checkpoint(&resume_from, &resume_path))
      throw std::runtime_error(opt.out_dir + ": no checkpoint to resume from");
    // The run continues with the configuration it started with.
    cfg = config_from_json(json::parse(resume_from.config_json, resume_path + ": config_json"));
    saved_metrics = json::parse(resume_from.metrics_json, resume_path + ": metrics_json");
  } else {
    validate(cfg);
    if (!cfg.data_path.empty()) load_dataset(cfg.data_path);  // a bad file fails before anything is written
    if (!cfg.reference_run.empty()) load_reference_success(cfg.reference_run);
    if (folder.checkpoint_dir_in_use())
      throw std::runtime_error(opt.out_dir +
                               ": already holds a run; use --resume to continue it or another --out");
    fs::create_directories(opt.out_dir);
  }
  fs::create_directories(folder.checkpoint_dir());
  ProgressLog log(folder.progress_path(), opt.quiet);

  const MethodInfo& info = method_info(cfg.method);
  auto method = info.make(cfg);
  std::vector<double> reference;
  if (!cfg.reference_run.empty()) reference = load_reference_success(cfg.reference_run);
  const Dataset data = obtain_data(cfg, folder, log);
  json::write_file(folder.config_path(), to_json(cfg));
  const std::vector<Stage> stages = method->stream(cfg, data);

  LearnerConfig lc;
  lc.hidden = cfg.hidden;
  lc.lr = cfg.lr;
  // Bit-identical on any thread count.
  // Replay methods train their generator on another thread at the same time: the learner keeps one core.
  lc.threads = uses_generator(cfg.method) ? 1 : cfg.threads;
  lc.adaptive_threads = lc.threads > 1;
  Learner learner(lc, derive_seed(cfg.seed, "learner"));
  Evaluator evaluator(cfg.threads);

  SuccessMatrix matrix, gen_loss;
  json::Value fidelity_rows = json::Value::array();  // replay_fidelity: one object per stage
  Dataset held_out;                                  // the fidelity probes' real side, collected on need
  auto obtain_held_out = [&]() -> const Dataset& {
    if (held_out.trajectories.empty()) {
      log.status("collecting held-out demonstrations for the replay-fidelity measures");
      held_out =
          collect_held_out(cfg.data_seed, std::min(kFidelityHeldOutPerTask, cfg.demos_per_task), cfg.threads);
    }
    return held_out;
  };
  std::vector<long long> stage_rss;
  double t_replay = 0, t_learner = 0, t_generator = 0, t_eval = 0, t_prev_total = 0;
  int first_stage = 0;
  if (opt.resume) {
    for (const ModelState& m : resume_from.models)
      if (m.name == "learner") restore_model(m, learner.params(), &learner.optimizer(), resume_path);
    method->load_state(resume_from.models, resume_path);
    auto read_matrix = [](const json::Value& rows, SuccessMatrix& out) {
      if (rows.is_null()) return;
      for (const json::Value& row : rows.as_array()) {
        std::vector<double> r;
        for (const json::Value& x : row.as_array()) r.push_back(x.is_null() ? kNaN : x.as_double());
        out.push_back(r);
      }
    };
    read_matrix(saved_metrics.at("success_matrix"), matrix);
    read_matrix(saved_metrics.at("generator_loss_matrix"), gen_loss);
    if (const json::Value* fr = saved_metrics.find("replay_fidelity"); fr && fr->is_array())
      fidelity_rows = *fr;
    for (const json::Value& x : saved_metrics.at("per_stage_peak_rss_bytes").as_array())
      stage_rss.push_back(x.as_int());
    const json::Value& t = saved_metrics.at("timing_s");
    t_replay = t.at("replay").as_double();
    t_learner = t.at("learner").as_double();
    t_generator = t.at("generator").as_double();
    t_eval = t.at("eval").as_double();
    t_prev_total = t.at("total").as_double();
    first_stage = static_cast<int>(resume_from.stages_done);
    json::Value f;
    f.set("checkpoint", resume_path);
    log.record(first_stage, "resume", f);
  }

  const json::Value binary = binary_info();
  {
    json::Value f;
    f.set("binary", binary);
    log.record(first_stage, opt.resume ? "binary (resume)" : "binary", f);
  }
  auto build_metrics = [&](bool complete) {
    const ContinualMetrics cm = compute_metrics(stages, matrix, reference, info.single_task);
    json::Value m;
    m.set("benchmark", cfg.benchmark);
    m.set("method", cfg.method);
    m.set("generator", info.generator ? json::Value(info.generator) : json::Value());
    m.set("preset", cfg.preset);
    m.set("seed", cfg.seed);
    m.set("complete", complete);
    std::vector<std::string> tasks, stage_names;
    for (int i = 0; i < kNumTasks; ++i) tasks.push_back(task_entry(i).info.name);
    for (const Stage& s : stages) stage_names.push_back(s.name);
    m.set("tasks", tasks);
    m.set("stages", stage_names);
    m.set("stages_done", static_cast<int>(matrix.size()));
    m.set("episodes_per_task", cfg.eval_episodes);
    json::Value rows = json::Value::array();
    for (const auto& r : matrix) rows.push_back(r);
    m.set("success_matrix", rows);
    const json::Value summary = metrics_to_json(cm);
    for (const auto& [k, v] : summary.as_object()) m.set(k, v);
    m.set("reference_run", cfg.reference_run.empty() ? json::Value() : json::Value(cfg.reference_run));
    if (info.generator) {
      json::Value g = json::Value::array();
      for (const auto& r : gen_loss) g.push_back(r);
      m.set("generator_loss_matrix", g);
    } else {
      m.set("generator_loss_matrix", nullptr);
    }
    m.set("replay_fidelity", method->measures_fidelity() ? fidelity_rows : json::Value());
    json::Value timing;
    timing.set("replay", t_replay);
    timing.set("learner", t_learner);
    timing.set("generator", t_generator);
    timing.set("eval", t_eval);
    timing.set("total", t_prev_total + log.elapsed_s());
    m.set("timing_s", timing);
    long long peak = 0;
    for (long long r : stage_rss) peak = std::max(peak, r);
    m.set("peak_rss_bytes", peak);
    m.set("per_stage_peak_rss_bytes", stage_rss);
    m.set("binary", binary);  // the binary that wrote this file (a resumed run: the resuming one)
    return m;
  };

  const int n = static_cast<int>(stages.size());
  RunEta eta_model(stage_work(cfg, *method, stages, data), uses_generator(cfg.method));
  for (int s = first_stage; s < n; ++s) {
    if (opt.stop_after_stages > 0 && s >= opt.stop_after_stages) break;
    reset_peak_rss();
    const double stage_start = log.elapsed_s();
    eta_model.stage_started();
    auto eta = [&] { return format_duration(eta_model.remaining(s, log.elapsed_s() - stage_start)); };
    StageContext ctx{cfg, data, stages, s, learner, nullptr, nullptr};
    const std::string prefix =
        "[stage " + std::to_string(s + 1) + "/" + std::to_string(n) + " " + stages[s].name + "] ";
    ctx.on_epoch = [&](const char* phase, const EpochReport& r) {
      json::Value f;
      f.set("epoch", r.epoch);
      f.set("epochs", r.epochs);
      f.set("loss", r.mean_loss);
      log.record(s, phase, f);
      eta_model.learner_at(static_cast<double>(r.epoch) / r.epochs, log.elapsed_s() - stage_start);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s%s epoch %d/%d loss %.5f | run time left ~%s", prefix.c_str(), phase,
                    r.epoch, r.epochs, r.mean_loss, eta().c_str());
      log.status(buf);
    };
    ctx.on_phase = [&](const char* phase, const json::Value& fields, const std::string& status) {
      log.record(s, phase, fields);
      const double t = log.elapsed_s() - stage_start;
      if (std::string(phase) == "replay") eta_model.replay_done(t);
      if (const json::Value* step = fields.find("step"); step && std::string(phase) == "generator")
        eta_model.generator_at(step->as_double(), t);
      log.status(prefix + status + " | run time left ~" + eta());
    };
    const double t0 = log.elapsed_s();
    method->learn_stage(ctx);
    t_replay += ctx.replay_s;
    t_learner += ctx.learner_s >= 0 ? ctx.learner_s : log.elapsed_s() - t0;
    t_generator += ctx.generator_s;

    log.status(prefix + "evaluating " + std::to_string(cfg.eval_episodes) +
               " episodes per task | run time left ~" + eta());
    const double t1 = log.elapsed_s();
    EvalOptions eo;
    eo.episodes = cfg.eval_episodes;
    eo.max_steps = cfg.eval_max_steps;
    eo.seed = cfg.seed;
    std::vector<double> row(kNumTasks, kNaN);
    for (const TaskEval& te : evaluator.evaluate(learner.view(), method->eval_tasks(stages, s), eo))
      row[te.task_index] = te.rate();
    t_eval += log.elapsed_s() - t1;
    matrix.push_back(row);
    json::Value f;
    f.set("success", row);
    if (info.generator) {
      const std::vector<double> losses = method->generator_losses(data);
      if (!losses.empty()) {
        gen_loss.push_back(losses);
        f.set("generator_loss", losses);
      }
    }
    std::string fidelity_text;
    if (method->measures_fidelity()) {
      const std::vector<TaskFidelity> fid = method->replay_fidelity(data, obtain_held_out());
      json::Value per = json::Value::object({});
      for (const TaskFidelity& tf : fid) per.set(task_entry(tf.task).info.name, fidelity_to_json(tf));
      fidelity_rows.push_back(per);
      f.set("replay_fidelity", per);
      fidelity_text = fidelity_summary(fid);
    }
    stage_rss.push_back(peak_rss_bytes());
    log.record(s, "eval", f);
    {
      double sum = 0;
      int evaluated = 0;
      for (double x : row)
        if (std::isfinite(x)) {
          sum += x;
          ++evaluated;
        }
      char buf[128];
      std::snprintf(buf, sizeof buf, "average success %.1f%% over %d tasks",
                    evaluated ? 100 * sum / evaluated : 0.0, evaluated);
      log.note(prefix + "evaluated: " + buf +
               (fidelity_text.empty() ? "" : "; replay fidelity " + fidelity_text));
    }

    const json::Value metrics = build_metrics(s + 1 == n);
    json::write_file(folder.metrics_path(), metrics);
    const std::string figure = generator_loss_svg(metrics);
    if (!figure.empty()) write_file_atomic(folder.generator_loss_figure_path(), figure);
    CheckpointData ck;
    ck.config_json = json::dump(to_json(cfg), 0);
    ck.metrics_json = json::dump(metrics, 0);
    ck.stages_done = static_cast<std::uint32_t>(s + 1);
    ck.models.push_back(capture_model("learner", learner.params(), &learner.optimizer()));
    for (ModelState& m : method->save_state()) ck.models.push_back(std::move(m));
    save_checkpoint(folder.checkpoint_path(s + 1), ck);
    eta_model.stage_done(s, ctx.replay_s, ctx.learner_s >= 0 ? ctx.learner_s : t1 - t0, ctx.generator_s,
                         log.elapsed_s() - t1);
  }
  log.finish_status();
  if (static_cast<int>(matrix.size()) == n) {  // a finished run exports its last stage (trainer/export.hpp)
    ExportOptions export_opt;
    export_opt.run_dir = opt.out_dir;
    export_opt.quiet = opt.quiet;
    export_run(export_opt);
  }
  return build_metrics(static_cast<int>(matrix.size()) == n);
}

}  // namespace tdgr
