#include "trainer/run_config.hpp"

#include <algorithm>
#include <stdexcept>

#include "runtime/version.hpp"
#include "trainer/replay/window_generator.hpp"

namespace tdgr {

namespace {
struct PresetRow {
  const char* name;
  int demos_per_task, epochs_per_stage, multitask_epochs, eval_episodes;
  const char* unet;
  long gen_steps, gen_warmup_steps;
  int gen_batch_size;
  double gen_lr;
  const char* sampler;
  int ddim_steps;
  const char* prediction;
  const char* window_norm;
};
// The one preset table. smoke: seconds, for CI. quick: minutes. default: the laptop CW10 run (multitask
// reaches ~95% after 10 epochs here; 30 leaves margin). paper: the appendix's values (finetune 250 epochs
// per task, multitask 500, 100 evaluation episodes).
// Generators: smoke a tiny U-net for a few steps; default the 1.05 M-parameter small U-net, 8k steps per
// stage plus 12k at the first (the reference: 10k plus 50k) at a 6x larger step size (with 5k steps at
// 3e-4 a CW10 run forgot push-wall entirely at the next stage), and DDIM with 50 steps for replay; paper the
// reference's U-net, steps, effective batch (32 x 2 accumulated) and lr, and full DDPM.
constexpr PresetRow kPresets[] = {
    {"smoke", 4, 1, 1, 2, "tiny", 20, 20, 8, 1e-3, "ddim", 4, "x0", "task"},
    {"quick", 100, 5, 5, 20, "small", 1000, 2000, 32, 3e-4, "ddim", 20, "x0", "task"},
    {"default", 100, 30, 30, 100, "small", 8000, 12000, 32, 6e-4, "ddim", 50, "x0", "task"},
    {"paper", 100, 250, 500, 100, "paper", 10000, 50000, 64, 1e-4, "ddpm", 50, "epsilon", "none"},
};
}  // namespace

std::vector<std::string> preset_names() {
  std::vector<std::string> n;
  for (const auto& p : kPresets) n.push_back(p.name);
  return n;
}

const std::vector<std::string>& method_names() {
  static const std::vector<std::string> names{"finetune", "multitask", "single", "tdgr", "dgr", "cril"};
  return names;
}

bool uses_generator(const std::string& method) {
  return method == "tdgr" || method == "dgr" || method == "cril";
}

RunConfig preset_config(const std::string& preset) {
  for (const auto& p : kPresets) {
    if (preset != p.name) continue;
    RunConfig c;
    c.preset = p.name;
    c.demos_per_task = p.demos_per_task;
    c.epochs_per_stage = p.epochs_per_stage;
    c.multitask_epochs = p.multitask_epochs;
    c.eval_episodes = p.eval_episodes;
    c.unet = p.unet;
    c.gen_steps = p.gen_steps;
    c.gen_warmup_steps = p.gen_warmup_steps;
    c.gen_batch_size = p.gen_batch_size;
    c.gen_lr = p.gen_lr;
    c.sampler = p.sampler;
    c.ddim_steps = p.ddim_steps;
    c.prediction = p.prediction;
    c.window_norm = p.window_norm;
    return c;
  }
  std::string names;
  for (const auto& n : preset_names()) names += (names.empty() ? "" : ", ") + n;
  throw std::runtime_error("--preset: unknown preset '" + preset + "'; valid: " + names);
}

void validate(const RunConfig& c) {
  auto positive = [](const char* field, long long v) {
    if (v <= 0)
      throw std::runtime_error(std::string(field) + ": expected a positive number, found " +
                               std::to_string(v));
  };
  if (c.benchmark != "cw10" && c.benchmark != "cw20" && c.benchmark != "bb10")
    throw std::runtime_error("--benchmark: unknown benchmark '" + c.benchmark + "'; valid: cw10, cw20, bb10");
  const auto& m = method_names();
  if (std::find(m.begin(), m.end(), c.method) == m.end())
    throw std::runtime_error("--method: unknown method '" + c.method +
                             "'; valid: finetune, multitask, single, tdgr, dgr, cril");
  positive("--batch-size", c.batch_size);
  positive("--epochs", c.epochs_per_stage);
  positive("--multitask-epochs", c.multitask_epochs);
  if (c.first_stage_epochs < 0)
    throw std::runtime_error("--first-stage-epochs: expected 0 (the same as --epochs) or more, found " +
                             std::to_string(c.first_stage_epochs));
  positive("--eval-episodes", c.eval_episodes);
  positive("--demos-per-task", c.demos_per_task);
  positive("--threads", c.threads);
  positive("eval max_steps", c.eval_max_steps);
  if (!(c.replay_ratio > 0 && c.replay_ratio < 1))
    throw std::runtime_error("--replay-ratio: expected a number in (0, 1), found " +
                             std::to_string(c.replay_ratio));
  const auto& layouts = unet_layout_names();
  if (std::find(layouts.begin(), layouts.end(), c.unet) == layouts.end())
    throw std::runtime_error("--unet: unknown layout '" + c.unet +
                             "'; valid: tiny, small, small-skip, default, paper");
  if (c.sampler != "ddpm" && c.sampler != "ddim")
    throw std::runtime_error("--sampler: unknown sampler '" + c.sampler + "'; valid: ddpm, ddim");
  if (c.prediction != "epsilon" && c.prediction != "x0" && c.prediction != "v")
    throw std::runtime_error("--prediction: unknown target '" + c.prediction + "'; valid: epsilon, x0, v");
  if (c.window_norm != "task" && c.window_norm != "none")
    throw std::runtime_error("--window-norm: unknown normalisation '" + c.window_norm +
                             "'; valid: task, none");
  if (c.replay_source != "generator" && c.replay_source != "oracle")
    throw std::runtime_error("--replay: unknown replay source '" + c.replay_source +
                             "'; valid: generator, oracle");
  if (c.replay_source == "oracle" && c.method != "tdgr" && c.method != "dgr")
    throw std::runtime_error(
        "--replay oracle: only for --method tdgr or dgr (it replays through their budget)");
  positive("--horizon", c.horizon);
  positive("--gen-steps", c.gen_steps);
  if (c.gen_warmup_steps < 0) throw std::runtime_error("--gen-warmup-steps: expected 0 or more");
  positive("--gen-batch-size", c.gen_batch_size);
  positive("--diffusion-steps", c.diffusion_steps);
  positive("--ddim-steps", c.ddim_steps);
  if (c.ddim_steps > c.diffusion_steps)
    throw std::runtime_error("--ddim-steps: expected at most --diffusion-steps (" +
                             std::to_string(c.diffusion_steps) + "), found " + std::to_string(c.ddim_steps));
  if (!(c.gen_lr > 0)) throw std::runtime_error("--gen-lr: expected a positive number");
  if (!(c.lr > 0)) throw std::runtime_error("--lr: expected a positive number");
  if (c.lr_schedule != "constant" && c.lr_schedule != "cosine")
    throw std::runtime_error("--lr-schedule: unknown schedule '" + c.lr_schedule + "'; valid: constant, cosine");
  if (c.hidden.empty()) throw std::runtime_error("learner.hidden: expected at least one layer");
  for (int h : c.hidden) positive("learner.hidden", h);
}

json::Value to_json(const RunConfig& c) {
  json::Value v;
  v.set("benchmark", c.benchmark);
  v.set("method", c.method);
  v.set("generator", uses_generator(c.method) ? json::Value("diffusion") : json::Value());
  v.set("preset", c.preset);
  v.set("seed", c.seed);
  v.set("threads", c.threads);
  json::Value data;
  data.set("path", c.data_path);
  data.set("demos_per_task", c.demos_per_task);
  data.set("collect_seed", c.data_seed);
  data.set("fnv1a64", c.data_checksum);
  v.set("data", data);
  json::Value learner;
  learner.set("hidden", c.hidden);
  learner.set("lr", c.lr);
  learner.set("batch_size", c.batch_size);
  learner.set("lr_schedule", c.lr_schedule);
  learner.set("epochs_per_stage", c.epochs_per_stage);
  learner.set("multitask_epochs", c.multitask_epochs);
  learner.set("first_stage_epochs", c.first_stage_epochs);
  v.set("learner", learner);
  json::Value eval;
  eval.set("episodes", c.eval_episodes);
  eval.set("max_steps", c.eval_max_steps);
  v.set("eval", eval);
  json::Value replay;
  replay.set("ratio", c.replay_ratio);
  replay.set("unet", c.unet);
  replay.set("horizon", c.horizon);
  replay.set("gen_steps", static_cast<long long>(c.gen_steps));
  replay.set("gen_warmup_steps", static_cast<long long>(c.gen_warmup_steps));
  replay.set("gen_batch_size", c.gen_batch_size);
  replay.set("gen_lr", c.gen_lr);
  replay.set("diffusion_steps", c.diffusion_steps);
  replay.set("sampler", c.sampler);
  replay.set("ddim_steps", c.ddim_steps);
  replay.set("prediction", c.prediction);
  replay.set("window_norm", c.window_norm);
  replay.set("source", c.replay_source);
  v.set("replay", replay);
  v.set("reference_run", c.reference_run.empty() ? json::Value() : json::Value(c.reference_run));
  json::Value ver;
  ver.set("report", version_report("tdgr"));
  ver.set("tdgr", version());
  v.set("version", ver);
  return v;
}

RunConfig config_from_json(const json::Value& v) {
  RunConfig c;
  c.benchmark = v.at("benchmark").as_string();
  c.method = v.at("method").as_string();
  c.preset = v.at("preset").as_string();
  c.seed = v.at("seed").as_uint64();
  c.threads = static_cast<int>(v.at("threads").as_int());
  const json::Value& data = v.at("data");
  c.data_path = data.at("path").as_string();
  c.demos_per_task = static_cast<int>(data.at("demos_per_task").as_int());
  c.data_seed = data.at("collect_seed").as_uint64();
  c.data_checksum = data.at("fnv1a64").as_string();
  const json::Value& learner = v.at("learner");
  c.hidden.clear();
  for (const json::Value& h : learner.at("hidden").as_array())
    c.hidden.push_back(static_cast<int>(h.as_int()));
  c.lr = learner.at("lr").as_double();
  // absent in runs written before the option existed, which kept the lr constant
  c.lr_schedule = learner.contains("lr_schedule") ? learner.at("lr_schedule").as_string() : "constant";
  c.batch_size = static_cast<int>(learner.at("batch_size").as_int());
  c.epochs_per_stage = static_cast<int>(learner.at("epochs_per_stage").as_int());
  c.multitask_epochs = static_cast<int>(learner.at("multitask_epochs").as_int());
  if (learner.contains("first_stage_epochs"))  // absent in runs written before the flag existed
    c.first_stage_epochs = static_cast<int>(learner.at("first_stage_epochs").as_int());
  const json::Value& eval = v.at("eval");
  c.eval_episodes = static_cast<int>(eval.at("episodes").as_int());
  c.eval_max_steps = static_cast<int>(eval.at("max_steps").as_int());
  if (v.contains("replay")) {  // absent in runs written before generative replay existed
    const json::Value& r = v.at("replay");
    c.replay_ratio = r.at("ratio").as_double();
    c.unet = r.at("unet").as_string();
    c.horizon = static_cast<int>(r.at("horizon").as_int());
    c.gen_steps = static_cast<long>(r.at("gen_steps").as_int());
    c.gen_warmup_steps = static_cast<long>(r.at("gen_warmup_steps").as_int());
    c.gen_batch_size = static_cast<int>(r.at("gen_batch_size").as_int());
    c.gen_lr = r.at("gen_lr").as_double();
    c.diffusion_steps = static_cast<int>(r.at("diffusion_steps").as_int());
    c.sampler = r.at("sampler").as_string();
    c.ddim_steps = static_cast<int>(r.at("ddim_steps").as_int());
    c.prediction = r.contains("prediction") ? r.at("prediction").as_string() : "epsilon";
    // absent in runs written before the options existed, which replayed raw generated windows
    c.window_norm = r.contains("window_norm") ? r.at("window_norm").as_string() : "none";
    c.replay_source = r.contains("source") ? r.at("source").as_string() : "generator";
  }
  const json::Value& ref = v.at("reference_run");
  c.reference_run = ref.is_null() ? "" : ref.as_string();
  validate(c);
  return c;
}

}  // namespace tdgr
