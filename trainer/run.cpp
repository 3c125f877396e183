#include "trainer/run.hpp"

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "tdgr/process_memory.hpp"
#include "tdgr/task_registry.hpp"
#include "trainer/atomic_file.hpp"
#include "trainer/build_info.hpp"
#include "trainer/checkpoint.hpp"
#include "trainer/collect.hpp"
#include "trainer/config_fields.hpp"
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
#include "trainer/run_lock.hpp"
#include "trainer/run_metrics.hpp"

namespace fs = std::filesystem;

namespace tdgr {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A run evaluates its tasks as its demonstrations were collected.
void check_reset_obs(const Dataset& ds, const RunConfig& cfg, const std::string& path) {
  if (ds.reset_obs != cfg.eval.reset_obs)
    throw std::runtime_error(path + ": collected with --reset-obs " + reset_obs_name(ds.reset_obs) +
                             ", but the run's is " + reset_obs_name(cfg.eval.reset_obs) +
                             " (pass --reset-obs " + reset_obs_name(ds.reset_obs) + ")");
}

Dataset obtain_data(RunConfig& cfg, const RunFolder& folder, ProgressLog& log) {
  std::string path = cfg.data.path;
  // A run folder that moved with the demonstrations it collected: they are where the folder is now.
  if (!path.empty() && !fs::exists(path) && !cfg.data.fnv1a64.empty() && fs::exists(folder.demos_path()))
    path = folder.demos_path();
  if (path.empty()) {
    path = folder.demos_path();
    if (!fs::exists(path)) {
      log.status("collecting " + std::to_string(cfg.data.demos_per_task) + " expert demonstrations per task");
      save_dataset(path, collect_demonstrations(demonstration_options(cfg), nullptr));
      json::Value f;
      f.set("file", path);
      log.record(0, "collect", f);
    }
  }
  cfg.data.path = fs::absolute(path).lexically_normal().string();  // resumable from any working directory
  const std::string bytes = read_file(path);
  const std::string checksum = fnv1a64_hex(bytes);
  if (!cfg.data.fnv1a64.empty() && cfg.data.fnv1a64 != checksum)
    throw std::runtime_error(path + ": the dataset changed since the run started (checksum " + checksum +
                             ", config.json has " + cfg.data.fnv1a64 + ")");
  cfg.data.fnv1a64 = checksum;
  Dataset ds = parse_dataset(bytes, path);
  check_reset_obs(ds, cfg, path);
  return ds;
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
    if (replays) w.replay_states = static_cast<double>(replay_samples(cfg.replay.ratio, pairs));
    const int epochs = method.learner_epochs(cfg, static_cast<int>(s));
    w.learner_samples = static_cast<double>(pairs + w.replay_states) * epochs;
    if (uses_generator(cfg.method) && cfg.replay.source == ReplaySource::Generator)
      w.generator_steps = static_cast<double>(stage_generator_steps(cfg, static_cast<int>(s)));
    w.eval_episodes = static_cast<double>(cfg.eval.episodes) *
                      static_cast<double>(method.eval_tasks(stages, static_cast<int>(s)).size());
    // stored replay is a copy, not a sampler: no replay time to speak of
    if (cfg.replay.source != ReplaySource::Generator) w.replay_states = 0;
    work.push_back(w);
  }
  return work;
}

}  // namespace

std::vector<double> load_reference_success(const std::string& run_dir) {
  const RunMetrics m = load_run_metrics(run_dir);
  const MethodInfo* method = find_method_info(m.method);
  if (!method || !method->single_task)
    throw std::runtime_error(run_dir + "/metrics.json: method: expected a 'single' reference run, found '" +
                             m.method + "'");
  if (!m.complete) throw std::runtime_error(run_dir + "/metrics.json: the reference run is not complete");
  return m.summary.final_success;
}

namespace {

// tdgr train --continue: the folder's run must be the one asked for.
void require_same_run(const RunConfig& stored, const RunConfig& given, const std::string& dir) {
  const std::string differs = run_configuration_difference(stored, given, dir);
  if (!differs.empty())
    throw std::runtime_error(dir + ": holds a run of another configuration (" + differs +
                             "); use another --out");
}

// The folder a run writes to, checked, and (when resuming) the checkpoint it continues from.
struct RunStart {
  RunLock lock;  // held for the life of the run: one writer per folder
  RunConfig cfg;
  CheckpointData checkpoint;    // resuming: the newest one that loads
  std::string checkpoint_path;  // "" for a fresh run
};

RunStart open_run_folder(RunConfig cfg, const RunOptions& opt, const RunFolder& folder) {
  if (opt.out_dir.empty()) throw std::runtime_error("--out: a run directory is required");
  RunStart start;
  if (opt.resume && !fs::is_directory(opt.out_dir))
    throw std::runtime_error(opt.out_dir + ": no checkpoint to resume from");
  start.lock = RunLock(opt.out_dir);  // before any check: two writers must not both find the folder free
  // With the lock held, any temporary file is a killed writer's (a first checkpoint cut short used to
  // wedge the folder: "already holds a run" for train, "no checkpoint" for --resume).
  if (const int n = remove_stale_temporaries(opt.out_dir))
    std::fprintf(stderr, "tdgr: removed %d temporary file%s left by a writer that was stopped mid-write\n", n,
                 n == 1 ? "" : "s");
  const bool resume = opt.resume || (opt.continue_run && folder.checkpoint_dir_in_use());
  if (resume) {
    if (!folder.newest_checkpoint(&start.checkpoint, &start.checkpoint_path))
      throw std::runtime_error(opt.out_dir + ": no checkpoint to resume from");
    // The run continues with the configuration it started with.
    RunConfig stored =
        config_from_json(json::parse(start.checkpoint.config_json, start.checkpoint_path + ": config_json"));
    if (opt.continue_run) require_same_run(stored, cfg, opt.out_dir);
    cfg = std::move(stored);
  } else {
    validate(cfg);
    // Absolute, so that `tdgr train --resume` finds it from any working directory.
    if (!cfg.data.path.empty()) cfg.data.path = fs::absolute(cfg.data.path).lexically_normal().string();
    // a bad file, or one collected otherwise, fails before anything is written
    if (!cfg.data.path.empty()) check_reset_obs(load_dataset(cfg.data.path), cfg, cfg.data.path);
    if (!cfg.reference_run.empty()) load_reference_success(cfg.reference_run);
    if (folder.checkpoint_dir_in_use())
      throw std::runtime_error(opt.out_dir +
                               ": already holds a run; use --resume to continue it or another --out");
    fs::create_directories(opt.out_dir);
  }
  fs::create_directories(folder.checkpoint_dir());
  start.cfg = std::move(cfg);
  return start;
}

LearnerConfig learner_config(const RunConfig& cfg) {
  LearnerConfig lc;
  lc.hidden = cfg.learner.hidden;
  lc.lr = cfg.learner.lr;
  // Bit-identical on any thread count. Replay methods train their generator at the same time, on the
  // threads the learner leaves (learner_threads).
  lc.threads = learner_threads(cfg);
  lc.adaptive_threads = lc.threads > 1;
  return lc;
}

// One run's objects, from opening the folder to the last checkpoint: learn, evaluate and save each stage.
class TrainingRun {
 public:
  TrainingRun(RunConfig cfg, const RunOptions& opt)
      : opt_(opt),
        folder_(opt.out_dir),
        start_(open_run_folder(std::move(cfg), opt, folder_)),
        cfg_(start_.cfg),
        log_(folder_.progress_path(), opt.quiet),
        info_(method_info(cfg_.method)),
        method_(info_.make(cfg_)),
        reference_(cfg_.reference_run.empty() ? std::vector<double>{}
                                              : load_reference_success(cfg_.reference_run)),
        data_(obtain_data(cfg_, folder_, log_)),
        learner_(learner_config(cfg_), derive_seed(cfg_.seed, "learner")),
        evaluator_(cfg_.threads) {
    json::write_file(folder_.config_path(), to_json(cfg_));
    stages_ = method_->stream(cfg_, data_);
    describe_run();
    if (!start_.checkpoint_path.empty()) restore();
    metrics_.binary = binary_info();  // the binary that writes metrics.json (a resumed run: the resuming one)
    json::Value f;
    f.set("binary", metrics_.binary);
    log_.record(first_stage_, start_.checkpoint_path.empty() ? "binary" : "binary (resume)", f);
  }

  RunMetrics run() {
    const int n = static_cast<int>(stages_.size());
    RunEta eta(stage_work(cfg_, *method_, stages_, data_), uses_generator(cfg_.method));
    for (int s = first_stage_; s < n; ++s) {
      if (opt_.stop_after_stages > 0 && s >= opt_.stop_after_stages) break;
      run_stage(s, eta);
    }
    log_.finish_status();
    const bool complete = metrics_.stages_done() == n;
    if (complete) {  // a finished run exports its last stage (trainer/export.hpp)
      ExportOptions export_opt;
      export_opt.run_dir = opt_.out_dir;
      export_opt.quiet = opt_.quiet;
      export_run(export_opt);
    }
    return metrics_now(complete);
  }

 private:
  // The learner's and the method's state and what was measured, from the checkpoint.
  void restore() {
    const CheckpointData& ck = start_.checkpoint;
    for (const ModelState& m : ck.models)
      if (m.name == "learner")
        restore_model(m, learner_.params(), &learner_.optimizer(), start_.checkpoint_path);
    method_->load_state(ck.models, start_.checkpoint_path);
    const RunMetrics saved =
        run_metrics_from_json(json::parse(ck.metrics_json, start_.checkpoint_path + ": metrics_json"));
    metrics_.success_matrix = saved.success_matrix;
    if (metrics_.generator_loss_matrix)
      metrics_.generator_loss_matrix = saved.generator_loss_matrix.value_or(SuccessMatrix{});
    if (method_->measures_fidelity() && saved.replay_fidelity)
      metrics_.replay_fidelity = saved.replay_fidelity;
    metrics_.per_stage_peak_rss_bytes = saved.per_stage_peak_rss_bytes;
    metrics_.per_stage_learning_peak_rss_bytes = saved.per_stage_learning_peak_rss_bytes;
    metrics_.per_stage_start_rss_bytes = saved.per_stage_start_rss_bytes;
    metrics_.timing = saved.timing;
    previous_sessions_s_ = saved.timing.total;
    first_stage_ = static_cast<int>(ck.stages_done);
    json::Value f;
    f.set("checkpoint", start_.checkpoint_path);
    log_.record(first_stage_, "resume", f);
  }

  // What metrics.json says of the run itself, and which measures it holds.
  void describe_run() {
    RunMetrics& m = metrics_;
    m.benchmark = choice_name(cfg_.benchmark);
    m.method = cfg_.method;
    const std::optional<GeneratorFamily> generator = generator_family(cfg_);
    m.generator = generator ? choice_name(*generator) : "";
    m.preset = cfg_.preset;
    m.seed = cfg_.seed;
    for (int i = 0; i < kNumTasks; ++i) m.tasks.push_back(task_entry(i).info.name);
    for (const Stage& s : stages_) m.stages.push_back(s.name);
    m.episodes_per_task = cfg_.eval.episodes;
    m.reference_run = cfg_.reference_run;
    if (generator == GeneratorFamily::Diffusion) m.generator_loss_matrix.emplace();  // figure 4's losses
    if (method_->measures_fidelity()) m.replay_fidelity.emplace();
  }

  // metrics.json's content now.
  const RunMetrics& metrics_now(bool complete) {
    metrics_.complete = complete;
    metrics_.summary = compute_metrics(stages_, metrics_.success_matrix, reference_, info_.single_task);
    metrics_.timing.total = previous_sessions_s_ + log_.elapsed_s();
    return metrics_;
  }

  void run_stage(int s, RunEta& eta_model) {
    // Freed heap the allocator still holds would count as this stage's memory: hand it back first, so
    // that a stage's peak is what it holds live, not the fragments earlier stages left.
    malloc_trim(0);
    reset_peak_rss();
    metrics_.per_stage_start_rss_bytes.push_back(peak_rss_bytes());  // the peak just reset: resident now
    const double stage_start = log_.elapsed_s();
    eta_model.stage_started();
    auto eta = [&] { return format_duration(eta_model.remaining(s, log_.elapsed_s() - stage_start)); };
    const std::string prefix = "[stage " + std::to_string(s + 1) + "/" + std::to_string(stages_.size()) +
                               " " + stages_[s].name + "] ";
    StageContext ctx{cfg_, data_, stages_, s, learner_, nullptr, nullptr};
    ctx.on_epoch = [&](const char* phase, const EpochReport& r) {
      json::Value f;
      f.set("epoch", r.epoch);
      f.set("epochs", r.epochs);
      f.set("loss", r.mean_loss);
      log_.record(s, phase, f);
      eta_model.learner_at(static_cast<double>(r.epoch) / r.epochs, log_.elapsed_s() - stage_start);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s%s epoch %d/%d loss %.5f | run time left ~%s", prefix.c_str(), phase,
                    r.epoch, r.epochs, r.mean_loss, eta().c_str());
      log_.status(buf);
    };
    ctx.on_phase = [&](const char* phase, const json::Value& fields, const std::string& status) {
      log_.record(s, phase, fields);
      const double t = log_.elapsed_s() - stage_start;
      if (std::string(phase) == "replay") eta_model.replay_done(t);
      if (const json::Value* step = fields.find("step"); step && std::string(phase) == "generator")
        eta_model.generator_at(step->as_double(), t);
      log_.status(prefix + status + " | run time left ~" + eta());
    };
    const double t0 = log_.elapsed_s();
    method_->learn_stage(ctx);
    const double learner_s = ctx.learner_s >= 0 ? ctx.learner_s : log_.elapsed_s() - t0;
    metrics_.timing.replay += ctx.replay_s;
    metrics_.timing.learner += learner_s;
    metrics_.timing.generator += ctx.generator_s;

    log_.status(prefix + "evaluating " + std::to_string(cfg_.eval.episodes) +
                " episodes per task | run time left ~" + eta());
    const double t1 = log_.elapsed_s();
    evaluate_stage(s, prefix);
    save_stage(s);
    eta_model.stage_done(s, ctx.replay_s, ctx.learner_s >= 0 ? ctx.learner_s : t1 - t0, ctx.generator_s,
                         log_.elapsed_s() - t1);
  }

  // Success on the stage's evaluation tasks, the generator's loss and its replay's fidelity.
  void evaluate_stage(int s, const std::string& prefix) {
    EvalOptions eo;
    eo.episodes = cfg_.eval.episodes;
    eo.max_steps = cfg_.eval.max_steps;
    eo.reset_obs = cfg_.eval.reset_obs;
    eo.seed = cfg_.seed;
    std::vector<double> row(kNumTasks, kNaN);
    // the learning's peak (the stage's reset is at its start), then the evaluation's on its own
    const long long learning_peak = peak_rss_bytes();
    metrics_.per_stage_learning_peak_rss_bytes.push_back(learning_peak);
    malloc_trim(0);
    reset_peak_rss();
    const double t0 = log_.elapsed_s();
    const PolicyMasks masks = method_->policy_masks();
    eo.owner_limit = masks.task_owner_limit;
    for (const TaskEval& te :
         evaluator_.evaluate(with_masks(learner_.view(), masks), method_->eval_tasks(stages_, s), eo))
      row[te.task_index] = te.rate();
    metrics_.timing.eval += log_.elapsed_s() - t0;  // the episodes alone, not the generator's measures
    metrics_.success_matrix.push_back(row);
    json::Value f;
    f.set("success", row);
    if (metrics_.generator_loss_matrix) {
      const std::vector<double> losses = method_->generator_losses(data_);
      if (!losses.empty()) {
        metrics_.generator_loss_matrix->push_back(losses);
        f.set("generator_loss", losses);
      }
    }
    std::string fidelity_text;
    if (metrics_.replay_fidelity) {
      const StageFidelity fid = method_->replay_fidelity(data_, held_out());
      metrics_.replay_fidelity->push_back(fid);
      f.set("replay_fidelity", stage_fidelity_to_json(fid));
      fidelity_text = fidelity_summary(fid);
    }
    metrics_.per_stage_peak_rss_bytes.push_back(std::max(learning_peak, peak_rss_bytes()));
    log_.record(s, "eval", f);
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
    log_.note(prefix + "evaluated: " + buf +
              (fidelity_text.empty() ? "" : "; replay fidelity " + fidelity_text));
  }

  // metrics.json, the figure and the stage's checkpoint.
  // The checkpoint first, then metrics.json: a kill between the two leaves metrics.json a stage behind
  // the newest checkpoint (rewritten on resume), never a stage ahead of it.
  void save_stage(int s) {
    const RunMetrics& m = metrics_now(s + 1 == static_cast<int>(stages_.size()));
    const json::Value metrics = to_json(m);
    CheckpointData ck;
    ck.config_json = json::dump(to_json(cfg_), 0);
    ck.metrics_json = json::dump(metrics, 0);
    ck.stages_done = static_cast<std::uint32_t>(s + 1);
    ck.models.push_back(capture_model("learner", learner_.params(), &learner_.optimizer()));
    for (ModelState& model : method_->save_state()) ck.models.push_back(std::move(model));
    save_checkpoint(folder_.checkpoint_path(s + 1), ck);
    json::write_file(folder_.metrics_path(), metrics);
    const std::string figure = generator_loss_svg(m);
    if (!figure.empty()) write_file_atomic(folder_.generator_loss_figure_path(), figure);
    write_file_atomic(folder_.success_heatmap_path(), success_heatmap_svg(m));
    write_file_atomic(folder_.task_success_figure_path(), task_success_svg(m));
    folder_.prune_checkpoints(cfg_.keep_checkpoints);
  }

  // The fidelity probes' real side, collected on first need.
  const Dataset& held_out() {
    if (held_out_.trajectories.empty()) {
      log_.status("collecting held-out demonstrations for the replay-fidelity measures");
      held_out_ = collect_held_out(cfg_.data.collect_seed,
                                   std::min(kFidelityHeldOutPerTask, cfg_.data.demos_per_task), cfg_.threads,
                                   cfg_.eval.reset_obs);  // collected as the run's data
    }
    return held_out_;
  }

  const RunOptions& opt_;
  const RunFolder folder_;
  RunStart start_;
  RunConfig cfg_;
  ProgressLog log_;
  const MethodInfo& info_;
  std::unique_ptr<Method> method_;
  std::vector<double> reference_;
  Dataset data_;
  Learner learner_;
  Evaluator evaluator_;
  std::vector<Stage> stages_;
  RunMetrics metrics_;
  double previous_sessions_s_ = 0;  // a resumed run's wall time before this session
  int first_stage_ = 0;
  Dataset held_out_;
};

}  // namespace

std::string run_configuration_difference(const RunConfig& stored, RunConfig given, const std::string& dir) {
  if (!given.data.path.empty()) given.data.path = fs::absolute(given.data.path).lexically_normal().string();
  const std::string own = fs::absolute(RunFolder(dir).demos_path()).lexically_normal().string();
  if (given.data.path.empty() && fs::absolute(stored.data.path).lexically_normal().string() == own)
    given.data.path = stored.data.path;
  return config_difference(stored, given);
}

RunMetrics run_training(RunConfig cfg, const RunOptions& opt) {
  if (opt.continue_run && !opt.out_dir.empty() && fs::exists(RunFolder(opt.out_dir).metrics_path())) {
    RunMetrics done = load_run_metrics(opt.out_dir);
    if (done.complete) {
      require_same_run(config_from_json(json::parse_file(RunFolder(opt.out_dir).config_path())), cfg,
                       opt.out_dir);
      std::fprintf(stderr, "tdgr: %s: complete; nothing to do\n", opt.out_dir.c_str());
      return done;
    }
  }
  return TrainingRun(std::move(cfg), opt).run();
}

}  // namespace tdgr
