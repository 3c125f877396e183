#include "trainer/export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "schema/generator_generated.h"
#include "schema/policy_generated.h"
#include "tdgr/generator_file.hpp"
#include "tdgr/model_source.hpp"
#include "tdgr/policy_model.hpp"
#include "tdgr/task_registry.hpp"
#include "tdgr/version.hpp"
#include "trainer/atomic_file.hpp"
#include "trainer/checkpoint.hpp"
#include "trainer/checksummed_file.hpp"
#include "trainer/gan/wgan_gp.hpp"
#include "trainer/json.hpp"
#include "trainer/learner.hpp"
#include "trainer/methods/gan_replay.hpp"
#include "trainer/methods/method.hpp"
#include "trainer/methods/method_registry.hpp"
#include "trainer/methods/replay_common.hpp"
#include "trainer/quantize.hpp"
#include "trainer/replay/window_generator.hpp"
#include "trainer/run_config.hpp"
#include "trainer/run_folder.hpp"
#include "trainer/run_metrics.hpp"

namespace fs = std::filesystem;

namespace tdgr {

namespace {

std::string producer() { return std::string("tdgr ") + version(); }

// The requested checkpoint, or the newest that loads (a torn newest file falls back to the one before).
CheckpointData find_checkpoint(const ExportOptions& opt, std::string* path) {
  if (!fs::is_directory(opt.run_dir)) throw std::runtime_error(opt.run_dir + ": not a run directory");
  const RunFolder folder(opt.run_dir);
  if (opt.stage > 0) {
    *path = folder.checkpoint_path(opt.stage);
    if (!fs::exists(*path))
      throw std::runtime_error(*path + ": no checkpoint for --stage " + std::to_string(opt.stage));
    return load_checkpoint(*path);
  }
  CheckpointData newest;
  if (folder.newest_checkpoint(&newest, path)) return newest;
  throw std::runtime_error(opt.run_dir + ": no checkpoint to export (checkpoints/stage-NNN.tdgrc)");
}

const ModelState* find_model(const CheckpointData& c, const std::string& name) {
  for (const ModelState& m : c.models)
    if (m.name == name) return &m;
  return nullptr;
}

std::vector<std::string> cw10_names() {
  std::vector<std::string> n;
  for (int i = 0; i < task_count(); ++i) n.push_back(task_entry(i).info.name);
  return n;
}

// The generator's training target is the config's (runs from before the option read back as epsilon).
std::string generator_file_bytes(const RunConfig& cfg, const ModelState& state, int stage,
                                 const std::string& run_dir, const std::string& source, long long* params) {
  const bool time_conditioned = method_info(cfg.method).time_conditioned;
  const GeneratorTraining training = replay_generator_training(cfg);
  // Rebuilding the generator and loading the state checks every name and shape against the layout.
  WindowGenerator gen =
      make_unet_generator(cfg.replay.unet, cfg.replay.horizon, time_conditioned, training, cfg.seed);
  gen.load_state(state, source);
  diffusion::TemporalUnetConfig u = unet_layout(cfg.replay.unet).with_traj_time(time_conditioned);
  u.horizon = cfg.replay.horizon;

  flatbuffers::FlatBufferBuilder b(1 << 20);
  std::vector<flatbuffers::Offset<fb::GeneratorTensor>> weights;
  *params = 0;
  for (const TensorData& t : state.buffers) {
    if (t.name.rfind("ema/", 0) != 0) continue;
    auto name = b.CreateString(t.name.substr(4));
    auto data = b.CreateVector(t.data);
    weights.push_back(fb::CreateGeneratorTensor(b, name, static_cast<std::uint32_t>(t.rows),
                                                static_cast<std::uint32_t>(t.cols), data));
    *params += static_cast<long long>(t.data.size());
  }
  std::vector<std::uint32_t> mults(u.dim_mults.begin(), u.dim_mults.end());
  auto unet = fb::CreateUnetConfig(
      b, b.CreateString(cfg.replay.unet), static_cast<std::uint32_t>(u.horizon),
      static_cast<std::uint32_t>(u.state_channels), static_cast<std::uint32_t>(u.cond_channels),
      static_cast<std::uint32_t>(u.dim), b.CreateVector(mults), u.attention, u.traj_time, u.input_skip);
  const diffusion::DiffusionConfig& d = training.diffusion;
  auto schedule = fb::CreateSchedule(
      b, b.CreateString("cosine"), static_cast<std::uint32_t>(d.timesteps), d.cosine_s, d.max_beta,
      b.CreateString(choice_name(cfg.replay.prediction)), b.CreateString(diffusion::loss_name(d.loss)),
      d.clip_denoised, b.CreateString(choice_name(cfg.replay.sampler)),
      static_cast<std::uint32_t>(cfg.replay.ddim_steps), d.clip_range);
  // The trainer's generators run without a normaliser (trainer/diffusion/gaussian_diffusion.hpp).
  auto norm = fb::CreateNormalization(b, false);
  std::vector<flatbuffers::Offset<flatbuffers::String>> tasks;
  for (const std::string& n : cw10_names()) tasks.push_back(b.CreateString(n));
  std::vector<std::uint32_t> lengths;
  for (int k = 0; k < kNumTasks; ++k) lengths.push_back(static_cast<std::uint32_t>(gen.max_length(k)));
  flatbuffers::Offset<fb::TaskStandardization> standardization = 0;
  if (gen.standardizes()) {
    const TaskStandardizer& st = gen.standardizer();
    std::vector<float> mean, scale;  // task-major
    for (int k = 0; k < kNumTasks; ++k)
      for (int c = 0; c < kObsDim; ++c) {
        mean.push_back(st.mean()(k, c));
        scale.push_back(st.scale()(k, c));
      }
    standardization = fb::CreateTaskStandardization(b, b.CreateVector(mean), b.CreateVector(scale));
  }
  flatbuffers::Offset<fb::SpreadAnchor> anchor = 0;
  if (gen.anchors_spread()) {
    const SpreadAnchor& a = gen.spread_anchor();
    std::vector<float> within, pooled;  // task-major
    std::vector<std::uint32_t> frames;
    for (int k = 0; k < kNumTasks; ++k) {
      for (int c = 0; c < kObsDim; ++c) {
        within.push_back(a.within()(k, c));
        pooled.push_back(a.pooled()(k, c));
      }
      frames.push_back(static_cast<std::uint32_t>(a.frames()(0, k)));
    }
    anchor =
        fb::CreateSpreadAnchor(b, b.CreateVector(within), b.CreateVector(pooled), b.CreateVector(frames));
  }
  auto root = fb::CreateGenerator(
      b, kGeneratorSchemaVersion, b.CreateString(producer()), b.CreateString("temporal_unet"), unet, schedule,
      norm, b.CreateVector(tasks), b.CreateVector(lengths), state.optimizer_steps, training.ema.decay,
      b.CreateVector(weights), b.CreateString(run_dir), b.CreateString(cfg.method),
      static_cast<std::uint32_t>(stage), standardization, 0, anchor);
  fb::FinishSizePrefixedGeneratorBuffer(b, root);
  return checksummed_bytes(b.GetBufferPointer(), b.GetSize());
}

// The WGAN-GP generator of a --generator gan run (schema_version 2): its weights and BatchNorm running
// statistics as the checkpoint holds them, after rebuilding the pair from the checkpoint (which checks
// every name and shape against the layout).
std::string gan_generator_file_bytes(const RunConfig& cfg, const CheckpointData& ck, const std::string& model,
                                     bool time_conditioned, int stage, const std::string& run_dir,
                                     const std::string& source, long long* params) {
  const gan::GanConfig gc = gan_config(cfg, time_conditioned);
  gan::StateGan pair(gc, 0);
  pair.load_state(ck.models, model, source);
  const ModelState* state = find_model(ck, model);
  flatbuffers::FlatBufferBuilder b(1 << 20);
  std::vector<flatbuffers::Offset<fb::GeneratorTensor>> weights;
  *params = 0;
  auto add = [&](const TensorData& t) {
    weights.push_back(fb::CreateGeneratorTensor(b, b.CreateString(t.name), static_cast<std::uint32_t>(t.rows),
                                                static_cast<std::uint32_t>(t.cols), b.CreateVector(t.data)));
    *params += static_cast<long long>(t.data.size());
  };
  for (const TensorData& t : state->params) add(t);
  for (const TensorData& t : state->buffers)
    if (t.name != "max_length") add(t);  // the lengths have their own field
  std::vector<std::uint32_t> hidden(gc.generator_hidden.begin(), gc.generator_hidden.end());
  auto layout = fb::CreateGanConfig(
      b, static_cast<std::uint32_t>(gc.noise_dim), static_cast<std::uint32_t>(gc.state_dim),
      static_cast<std::uint32_t>(gc.num_tasks), gc.time_conditioned, static_cast<std::uint32_t>(gc.time_dim),
      static_cast<std::uint32_t>(gc.time_hidden), b.CreateVector(hidden), gc.bn_eps, gc.slope);
  std::vector<flatbuffers::Offset<flatbuffers::String>> tasks;
  for (const std::string& n : cw10_names()) tasks.push_back(b.CreateString(n));
  std::vector<std::uint32_t> lengths;
  for (int k = 0; k < kNumTasks; ++k) lengths.push_back(static_cast<std::uint32_t>(pair.max_length(k)));
  auto root = fb::CreateGenerator(
      b, kGanGeneratorSchemaVersion, b.CreateString(producer()), b.CreateString("wgan_gp"), 0, 0, 0,
      b.CreateVector(tasks), b.CreateVector(lengths), pair.critic_steps(), 0.0, b.CreateVector(weights),
      b.CreateString(run_dir), b.CreateString(cfg.method), static_cast<std::uint32_t>(stage), 0, layout);
  fb::FinishSizePrefixedGeneratorBuffer(b, root);
  return checksummed_bytes(b.GetBufferPointer(), b.GetSize());
}

// Verifies bytes with the runtime's loader before anything is written: an export that the runtime
// would refuse is a bug, reported as one.
void check_policy(const std::string& bytes, const std::string& path) {
  std::vector<std::uint64_t> aligned((bytes.size() + 7) / 8);
  std::copy(bytes.begin(), bytes.end(), reinterpret_cast<char*>(aligned.data()));
  PolicyModel m;
  const Status s = load_policy(aligned.data(), bytes.size(), &m);
  if (!s) throw std::runtime_error(path + ": the exported policy does not verify: " + s.what());
}
void check_generator(const std::string& bytes, const std::string& path) {
  std::vector<std::uint64_t> aligned((bytes.size() + 7) / 8);
  std::copy(bytes.begin(), bytes.end(), reinterpret_cast<char*>(aligned.data()));
  GeneratorInfo g;
  const Status s = load_generator(aligned.data(), bytes.size(), &g);
  if (!s) throw std::runtime_error(path + ": the exported generator does not verify: " + s.what());
}

}  // namespace

std::string policy_file_bytes(const MlpView& mlp, const PolicyProvenance& p,
                              const std::vector<int>& task_owner_limit, bool int8) {
  if (int8 && !task_owner_limit.empty())
    throw std::runtime_error("--int8: a policy with owner masks (PackNet) cannot be exported as int8");
  flatbuffers::FlatBufferBuilder b(1 << 20);
  std::vector<flatbuffers::Offset<fb::DenseLayer>> layers;
  for (int i = 0; i < mlp.num_layers; ++i) {
    const DenseLayerView& l = mlp.layers[i];
    const std::size_t n = static_cast<std::size_t>(l.in) * l.out;
    // Align every weight block to 64 bytes from the end of the buffer (FlatBuffers builds back to
    // front), so that in a 64-byte aligned buffer the rows start on cache lines.
    flatbuffers::Offset<flatbuffers::Vector<float>> w = 0, scale = 0;
    flatbuffers::Offset<flatbuffers::Vector<std::int8_t>> wq = 0;
    if (int8) {
      const QuantizedRows q = quantize_rows_symmetric(l.weight, l.out, l.in);
      b.ForceVectorAlignment(n, 1, 64);
      wq = b.CreateVector(q.q);
      scale = b.CreateVector(q.scale);
    } else {
      b.ForceVectorAlignment(n, sizeof(float), 64);
      w = b.CreateVector(l.weight, n);
    }
    auto bias = b.CreateVector(l.bias, static_cast<std::size_t>(l.out));
    flatbuffers::Offset<flatbuffers::Vector<std::uint8_t>> owner = 0;
    if (l.owner) {
      b.ForceVectorAlignment(static_cast<std::size_t>(l.in) * l.out, 1, 64);
      owner = b.CreateVector(l.owner, static_cast<std::size_t>(l.in) * l.out);
    }
    layers.push_back(fb::CreateDenseLayer(
        b, static_cast<std::uint32_t>(l.in), static_cast<std::uint32_t>(l.out),
        static_cast<fb::Activation>(static_cast<int>(l.activation)), w, bias, owner, wq, scale));
  }
  auto layer_vec = b.CreateVector(layers);
  std::vector<flatbuffers::Offset<flatbuffers::String>> tasks;
  for (const std::string& n : cw10_names()) tasks.push_back(b.CreateString(n));
  auto task_vec = b.CreateVector(tasks);
  const std::vector<float> low(kActionDim, -1.0f), high(kActionDim, 1.0f);
  auto low_vec = b.CreateVector(low);
  auto high_vec = b.CreateVector(high);
  flatbuffers::Offset<flatbuffers::Vector<float>> success = 0;
  if (!p.trainer_success.empty()) {
    std::vector<float> s;
    for (double v : p.trainer_success) s.push_back(v >= 0 ? static_cast<float>(v) : -1.0f);
    success = b.CreateVector(s);
  }
  auto prov = fb::CreateProvenance(
      b, b.CreateString(p.run_dir), b.CreateString(p.benchmark), b.CreateString(p.method),
      b.CreateString(p.preset), p.run_seed, static_cast<std::uint32_t>(p.stage), b.CreateString(p.stage_name),
      static_cast<std::uint32_t>(p.eval_episodes), static_cast<std::uint32_t>(p.eval_max_steps), success,
      static_cast<std::uint8_t>(p.reset_obs == ResetObs::metaworld ? 1 : 0));
  flatbuffers::Offset<flatbuffers::Vector<std::uint8_t>> limits = 0;
  if (!task_owner_limit.empty()) {
    std::vector<std::uint8_t> v;
    for (int x : task_owner_limit) v.push_back(static_cast<std::uint8_t>(x));
    limits = b.CreateVector(v);
  }
  // The lowest version that holds the file: a runtime from before the masks loads every file without them.
  const std::uint32_t version = int8                       ? kInt8PolicySchemaVersion
                                : task_owner_limit.empty() ? kPolicySchemaVersion
                                                           : kMaskedPolicySchemaVersion;
  auto root = fb::CreatePolicy(b, version, b.CreateString(producer()), kObsDim, kActionDim, task_vec, kObsDim,
                               layer_vec, 0, 0, low_vec, high_vec, prov, limits);
  fb::FinishSizePrefixedPolicyBuffer(b, root);
  return checksummed_bytes(b.GetBufferPointer(), b.GetSize());
}

ExportResult export_run(const ExportOptions& opt) {
  ExportResult r;
  const CheckpointData ck = find_checkpoint(opt, &r.checkpoint);
  r.stage = static_cast<int>(ck.stages_done);
  const json::Value config = json::parse(ck.config_json, r.checkpoint + ": config_json");
  const RunConfig cfg = config_from_json(config);
  const RunMetrics metrics =
      run_metrics_from_json(json::parse(ck.metrics_json, r.checkpoint + ": metrics_json"));

  const ModelState* learner_state = find_model(ck, "learner");
  if (!learner_state) throw std::runtime_error(r.checkpoint + ": no model 'learner'");
  LearnerConfig lc;
  lc.hidden = cfg.learner.hidden;
  lc.lr = cfg.learner.lr;
  Learner learner(lc, 0);
  restore_model(*learner_state, learner.params(), nullptr, r.checkpoint);
  r.policy_params = learner.num_params();

  PolicyProvenance p;
  p.run_dir = opt.run_dir;
  p.benchmark = choice_name(cfg.benchmark);
  p.method = cfg.method;
  p.preset = cfg.preset;
  p.run_seed = cfg.seed;
  p.stage = r.stage;
  p.eval_episodes = cfg.eval.episodes;
  p.eval_max_steps = cfg.eval.max_steps;
  p.reset_obs = cfg.eval.reset_obs;
  const std::size_t stage = static_cast<std::size_t>(r.stage);
  if (r.stage >= 1 && stage <= metrics.stages.size()) p.stage_name = metrics.stages[stage - 1];
  if (r.stage >= 1 && stage <= metrics.success_matrix.size()) {
    for (double x : metrics.success_matrix[stage - 1]) p.trainer_success.push_back(std::isnan(x) ? -1.0 : x);
    if (p.trainer_success.size() != static_cast<std::size_t>(kNumTasks)) p.trainer_success.clear();
  }

  // An int8 export goes beside the float one by default, never over it.
  const std::string out = !opt.out_dir.empty() ? opt.out_dir
                          : opt.int8           ? RunFolder(opt.run_dir).export_dir() + "-int8"
                                               : RunFolder(opt.run_dir).export_dir();
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw std::runtime_error(out + ": cannot create directory");

  // PackNet's owner masks, from the method's state in the checkpoint.
  std::unique_ptr<Method> method;
  PolicyMasks masks;
  if (method_info(cfg.method).masked_policy) {
    method = make_method(cfg);
    method->load_state(ck.models, r.checkpoint);
    masks = method->policy_masks();
  }

  r.policy_path = out + "/policy.tdgrp";
  const std::string policy =
      policy_file_bytes(with_masks(learner.view(), masks), p, masks.task_owner_limit, opt.int8);
  check_policy(policy, r.policy_path);

  std::string generator;
  if (const ModelState* g = find_model(ck, "generator"); g && method_info(cfg.method).window_replay &&
                                                         cfg.replay.source == ReplaySource::Generator &&
                                                         cfg.replay.generator == GeneratorFamily::Diffusion) {
    r.generator_path = out + "/generator.tdgrg";
    generator = generator_file_bytes(cfg, *g, r.stage, opt.run_dir, r.checkpoint, &r.generator_params);
    check_generator(generator, r.generator_path);
  }
  // A GAN run's generator: t-DGR's and DGR's "gan", CRIL's start-state "cril/start_gan".
  for (const char* model : {"gan", "cril/start_gan"})
    if (generator.empty() && cfg.replay.generator == GeneratorFamily::Gan && find_model(ck, model)) {
      r.generator_path = out + "/generator.tdgrg";
      generator = gan_generator_file_bytes(cfg, ck, model, method_info(cfg.method).time_conditioned, r.stage,
                                           opt.run_dir, r.checkpoint, &r.generator_params);
      check_generator(generator, r.generator_path);
    }
  if (!opt.c_source_name.empty() && !is_c_identifier(opt.c_source_name.c_str()))
    throw std::runtime_error("--c-source '" + opt.c_source_name +
                             "': expected a C identifier (letters, digits and _, not starting with a digit)");
  write_file_atomic(r.policy_path, policy);
  if (!generator.empty()) write_file_atomic(r.generator_path, generator);
  if (!opt.c_source_name.empty()) {
    std::vector<std::uint64_t> aligned(policy.size() / 8 + 1);  // load_policy wants 8-byte alignment
    std::memcpy(aligned.data(), policy.data(), policy.size());
    const Status s = write_model_source(aligned.data(), policy.size(), opt.c_source_name.c_str(), out.c_str(),
                                        r.policy_path.c_str());
    if (!s) throw std::runtime_error(r.policy_path + ": " + s.what());
    r.c_header_path = out + "/" + opt.c_source_name + ".h";
    r.c_source_path = out + "/" + opt.c_source_name + ".c";
  }
  if (!opt.quiet) {
    std::printf("exported stage %d (%s) of %s\n", r.stage, p.stage_name.c_str(), opt.run_dir.c_str());
    std::printf("  %s: policy, %lld parameters, %zu bytes\n", r.policy_path.c_str(), r.policy_params,
                policy.size());
    if (!generator.empty())
      std::printf("  %s: generator (%s), %lld parameters, %zu bytes\n", r.generator_path.c_str(),
                  cfg.replay.generator == GeneratorFamily::Gan
                      ? "WGAN-GP generator with its BatchNorm statistics"
                      : "EMA weights",
                  r.generator_params, generator.size());
    if (!r.c_header_path.empty())
      std::printf("  %s, %s: the policy as C source for flash (sizes as #defines)\n", r.c_header_path.c_str(),
                  r.c_source_path.c_str());
  }
  return r;
}

}  // namespace tdgr
