// Export at the end of a training run, and the exported files back in the runtime: the policy reaches
// exactly the success the trainer measured (same seeds, same forward), the generator file holds the
// EMA weights of the layout it names, and `tdgr export` picks stages and reports bad input clearly.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>

#include "schema/generator_generated.h"
#include "schema/policy_generated.h"
#include "tdgr/checksum.hpp"
#include "tdgr/generator_file.hpp"
#include "tdgr/policy_inference.hpp"
#include "tdgr/policy_loop.hpp"
#include "tdgr/policy_model.hpp"
#include "tdgr/task_registry.hpp"
#include "trainer/atomic_file.hpp"
#include "trainer/collect.hpp"
#include "trainer/diffusion/temporal_unet.hpp"
#include "trainer/export.hpp"
#include "trainer/json.hpp"
#include "trainer/learner.hpp"
#include "trainer/regularizers/packnet_masks.hpp"
#include "trainer/replay/window_generator.hpp"
#include "trainer/run.hpp"

using namespace tdgr;
namespace fs = std::filesystem;

namespace {

// A small dataset of the test case's own (CTest runs the cases as parallel processes, so a shared
// folder would be emptied under another case's feet).
std::string demos(const std::string& method, ResetObs reset_obs = ResetObs::fresh) {
  static std::map<std::string, std::string> made;  // once per process, although subcases rerun bodies
  const std::string name = method + (reset_obs == ResetObs::metaworld ? "-metaworld" : "");
  if (made.count(name)) return made[name];
  const std::string d = std::string(TDGR_TEST_TMP) + "/export-data-" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  CollectOptions co;
  co.per_task = 2;
  co.reset_obs = reset_obs;
  save_dataset(d + "/demos.tdgrd", collect_demonstrations(co, nullptr));
  return made[name] = d + "/demos.tdgrd";
}

RunConfig smoke(const std::string& method, ResetObs reset_obs = ResetObs::fresh) {
  RunConfig c = preset_config("smoke");
  c.method = method;
  c.eval.reset_obs = reset_obs;
  c.data.path = demos(method, reset_obs);
  c.learner.hidden = {32, 32};
  c.eval.episodes = 3;
  c.eval.max_steps = 50;
  c.learner.epochs_per_stage = 2;
  c.replay.unet = "tiny";
  c.replay.gen_steps = 8;
  c.replay.gen_warmup_steps = 4;
  return c;
}

struct File {
  std::vector<std::uint64_t> words;
  std::size_t size = 0;
  explicit File(const std::string& path) {
    const std::string bytes = read_file(path);
    words.resize(bytes.size() / 8 + 1);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    size = bytes.size();
  }
  char* bytes() { return reinterpret_cast<char*>(words.data()); }
  // After an edit: the checksum footer written again, as a producer that wrote wrong values would have
  // (so that the loader's value checks, not the checksum, are what refuses the file).
  void reseal() {
    write_checksum_footer(crc32c(bytes(), size - kChecksumFooterBytes),
                          reinterpret_cast<std::uint8_t*>(bytes()) + size - kChecksumFooterBytes);
  }
};

// A byte's offset in a file's buffer, for a pointer into the verified FlatBuffer.
std::ptrdiff_t offset_in(const File& file, const void* p) {
  return reinterpret_cast<const char*>(p) - reinterpret_cast<const char*>(file.words.data());
}

// The generator loader's message for the file with n bytes at `at` replaced (and the footer resealed).
std::string generator_refusal(const File& file, std::ptrdiff_t at, const void* bytes, std::size_t n) {
  File broken = file;
  std::memcpy(broken.bytes() + at, bytes, n);
  broken.reseal();
  GeneratorInfo gb;
  return load_generator(broken.words.data(), broken.size, &gb).what();
}

// The runtime's success on every task with the exported policy, episodes seeded as the trainer's and
// started the way the policy records (a task's episodes in order on one object): checked against the
// trainer's last row of the success matrix, task by task.
void check_runtime_success(const PolicyModel& model, const RunConfig& cfg, const json::Value& metrics) {
  const json::Value& last = metrics.at("success_matrix").at(9);
  LoopOptions lo;
  lo.max_steps = cfg.eval.max_steps;
  lo.latency_capacity = 1000;
  for (int t = 0; t < task_count(); ++t) {
    const char* name = task_entry(t).info.name;
    CAPTURE(std::string(name));
    Status st;
    auto task = create_task(name, &st);
    REQUIRE(task);
    task->set_reset_obs(model.reset_obs);
    RunPlan plan;
    REQUIRE(plan_policy_run(model, task->model(), lo, &plan).ok());
    std::vector<std::uint64_t> arena(plan.arena_bytes / 8 + 16);
    auto* base = reinterpret_cast<unsigned char*>(arena.data());
    base += (64 - reinterpret_cast<std::uintptr_t>(base) % 64) % 64;
    PolicyLoop loop;
    REQUIRE(loop.init(model, *task, lo, base, plan.arena_bytes).ok());
    int successes = 0;
    for (int e = 0; e < cfg.eval.episodes; ++e)
      successes +=
          loop.run_episode(policy_episode_seed(model.root->provenance()->run_seed(), name, e)).success;
    const double rate = double(successes) / cfg.eval.episodes;
    CHECK(rate == doctest::Approx(last.at(static_cast<std::size_t>(t)).as_double()));
    CHECK(model.trainer_success(t) == doctest::Approx(last.at(static_cast<std::size_t>(t)).as_double()));
  }
}

}  // namespace

TEST_CASE("export: a finished run exports its policy, which reaches the trainer's success in the runtime") {
  const std::string dir = std::string(TDGR_TEST_TMP) + "/export/finetune";
  const RunConfig cfg = smoke("finetune");
  // Trained once, although doctest runs this body once per subcase.
  static const json::Value metrics = [&] {
    fs::remove_all(dir);
    return to_json(run_training(cfg, RunOptions{dir, false, true, 0}));
  }();
  REQUIRE(fs::exists(dir + "/export/policy.tdgrp"));
  CHECK(!fs::exists(dir + "/export/generator.tdgrg"));  // finetune has no generator

  File file(dir + "/export/policy.tdgrp");
  PolicyModel model;
  const Status s = load_policy(file.words.data(), file.size, &model);
  REQUIRE_MESSAGE(s.ok(), s.what());
  CHECK(model.mlp.num_layers == 3);
  const fb::Provenance* p = model.root->provenance();
  REQUIRE(p);
  CHECK(p->stage() == 10);
  CHECK(p->method()->str() == "finetune");
  CHECK(p->stage_name()->str() == "peg-unplug-side");

  check_runtime_success(model, cfg, metrics);

  SUBCASE("tdgr export picks a stage and an output directory") {
    ExportOptions eo;
    eo.run_dir = dir;
    eo.stage = 3;
    eo.out_dir = dir + "/stage-3";
    eo.quiet = true;
    const ExportResult r = export_run(eo);
    CHECK(r.stage == 3);
    File f(r.policy_path);
    PolicyModel m3;
    REQUIRE(load_policy(f.words.data(), f.size, &m3).ok());
    CHECK(m3.root->provenance()->stage_name()->str() == "faucet-close");
    CHECK(m3.trainer_success(2) == doctest::Approx(metrics.at("success_matrix").at(2).at(2).as_double()));
  }
  SUBCASE("tdgr export --c-source writes the policy as C source beside it") {
    ExportOptions eo;
    eo.run_dir = dir;
    eo.out_dir = dir + "/flash";
    eo.quiet = true;
    eo.c_source_name = "cw10_policy";
    const ExportResult r = export_run(eo);
    CHECK(r.c_header_path == dir + "/flash/cw10_policy.h");
    REQUIRE(fs::exists(r.c_source_path));
    File f(r.policy_path);
    std::ifstream in(r.c_header_path);
    const std::string header((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(header.find("#define CW10_POLICY_MODEL_BYTES " + std::to_string(f.size) + "u") !=
          std::string::npos);
    eo.c_source_name = "not-an-identifier";
    CHECK_THROWS_WITH_AS(export_run(eo),
                         doctest::Contains("--c-source 'not-an-identifier': expected a C identifier"),
                         std::runtime_error);
  }
  SUBCASE("clear errors") {
    ExportOptions eo;
    eo.quiet = true;
    eo.run_dir = dir + "/nowhere";
    CHECK_THROWS_WITH_AS(export_run(eo), doctest::Contains("nowhere: not a run directory"),
                         std::runtime_error);
    eo.run_dir = dir;
    eo.stage = 11;
    CHECK_THROWS_WITH_AS(export_run(eo), doctest::Contains("no checkpoint for --stage 11"),
                         std::runtime_error);
  }
}

TEST_CASE("export: a run evaluated with Meta-World's reset observation records it, and tdgr-run follows it") {
  const std::string dir = std::string(TDGR_TEST_TMP) + "/export/finetune-metaworld";
  const RunConfig cfg = smoke("finetune", ResetObs::metaworld);
  fs::remove_all(dir);
  const json::Value metrics = to_json(run_training(cfg, RunOptions{dir, false, true, 0}));
  const std::string path = dir + "/export/policy.tdgrp";
  File file(path);
  PolicyModel model;
  REQUIRE(load_policy(file.words.data(), file.size, &model).ok());
  REQUIRE(model.root->provenance());
  CHECK(model.root->provenance()->reset_obs() == 1);
  CHECK(model.reset_obs == ResetObs::metaworld);

  // the runtime's loop, started the recorded way, reaches the trainer's success task by task (the
  // episodes of a task in order on one object, from a brand-new object's frame, as the trainer evaluates)
  check_runtime_success(model, cfg, metrics);

  // tdgr-run takes the recorded mode unless told otherwise, and says which it used
  const std::string out = dir + "/tdgr-run.out";
  const auto run = [&](const std::string& flags) {
    const std::string cmd = "'" + std::string(TDGR_RUN_BIN) + "' --model '" + path +
                            "' --tasks push --episodes 1 --max-steps 20 --allow-faults " + flags + " >'" +
                            out + "' 2>&1";
    CHECK(std::system(cmd.c_str()) == 0);
    return read_file(out);
  };
  CHECK(run("").find("--reset-obs metaworld (the trainer's)") != std::string::npos);
  CHECK(run("--reset-obs fresh").find("--reset-obs fresh (given; the trainer evaluated with the other)") !=
        std::string::npos);
}

TEST_CASE("export: a t-DGR run exports its generator's EMA weights with its layout and lengths") {
  const std::string dir = std::string(TDGR_TEST_TMP) + "/export/tdgr";
  fs::remove_all(dir);
  RunConfig cfg = smoke("tdgr");
  cfg.benchmark = Benchmark::CW10;
  // Two stages (as if stopped there; a finished run exports by itself, as the finetune case shows), then
  // tdgr export of the newest checkpoint.
  run_training(cfg, RunOptions{dir, false, true, 2});
  CHECK(!fs::exists(dir + "/export"));
  ExportOptions eo;
  eo.run_dir = dir;
  eo.quiet = true;
  const ExportResult er = export_run(eo);
  CHECK(er.stage == 2);
  REQUIRE(fs::exists(dir + "/export/policy.tdgrp"));
  REQUIRE(fs::exists(dir + "/export/generator.tdgrg"));
  File file(dir + "/export/generator.tdgrg");
  GeneratorInfo g;
  const Status s = load_generator(file.words.data(), file.size, &g);
  REQUIRE_MESSAGE(s.ok(), s.what());
  diffusion::TemporalUnetConfig u = unet_layout("tiny").with_traj_time(true);
  u.horizon = cfg.replay.horizon;
  CHECK(g.num_params == u.parameter_count());
  CHECK(g.root->unet()->traj_time());
  CHECK(g.root->unet()->layout()->str() == "tiny");
  CHECK(g.root->schedule()->timesteps() == static_cast<unsigned>(cfg.replay.diffusion_steps));
  CHECK(g.num_params == er.generator_params);
  CHECK(g.root->training_steps() == cfg.replay.gen_warmup_steps + 2 * cfg.replay.gen_steps);
  for (unsigned k = 0; k < 10; ++k)  // the two tasks it has seen: hammer, push-wall
    CHECK((g.root->max_trajectory_length()->Get(k) > 0) == (k < 2));
  // The per-task standardisation travels with it: a scale for every channel of a seen task, 0 elsewhere.
  REQUIRE(g.root->standardization());
  const auto* scale = g.root->standardization()->scale();
  REQUIRE(scale->size() == 10u * 39u);
  for (unsigned k = 0; k < 10; ++k)
    for (unsigned c = 0; c < 39; ++c) CHECK((scale->Get(k * 39 + c) > 0) == (k < 2));
  CHECK(g.root->schedule()->clip_range() == doctest::Approx(5.0));
  // So does the spread anchor: a fit for the seen tasks, none elsewhere; a negative spread is refused.
  REQUIRE(g.root->spread_anchor());
  const auto* frames = g.root->spread_anchor()->frames();
  REQUIRE(frames->size() == 10u);
  for (unsigned k = 0; k < 10; ++k) CHECK((frames->Get(k) > 0) == (k < 2));
  const float negative = -0.5f;
  CHECK(generator_refusal(file, offset_in(file, g.root->spread_anchor()->within()->data() + 4), &negative,
                          sizeof negative)
            .find("spread_anchor: task 0, channel 4") != std::string::npos);
  // Well-formed but wrong: a seen task's scale zeroed, or an unseen task given one, is refused.
  for (unsigned at : {0u * 39 + 3, 5u * 39 + 1}) {
    const float v = at < 39 ? 0.0f : 0.5f;
    CHECK_MESSAGE(generator_refusal(file, offset_in(file, scale->data() + at), &v, sizeof v)
                          .find("standardization: task") != std::string::npos,
                  "entry " << at);
  }
  // Well-formed and meaningless: an unknown sampler or prediction target (issue 22, case 7).
  for (const auto& [text, message] : {std::pair<const flatbuffers::String*, const char*>{
                                          g.root->schedule()->sampler(), "schedule.sampler: expected"},
                                      {g.root->schedule()->prediction(), "schedule.prediction: expected"}}) {
    CHECK_MESSAGE(
        generator_refusal(file, offset_in(file, text->c_str()), "Q", 1).find(message) != std::string::npos,
        message);
  }
  // Well-formed and not this net: a renamed tensor, a wider level than the tensors hold, an unknown layout
  // name (issue 22, case 7: "tensors that do not fit the U-net").
  auto offset_of = [&](const void* p) { return offset_in(file, p); };
  auto refused = [&](std::ptrdiff_t at, const void* bytes, std::size_t n, const std::string& message) {
    const std::string what = generator_refusal(file, at, bytes, n);
    CHECK_MESSAGE(what.find(message) != std::string::npos, what);
  };
  const fb::GeneratorTensor* t7 = g.root->weights()->Get(7);
  refused(offset_of(t7->name()->c_str()), "X", 1, "weights[7]: expected '" + t7->name()->str() + "'");
  const std::uint32_t three = 3;  // tiny's mults 1, 2 -> 1, 3: level 2 is 24 wide, its tensors 16
  refused(offset_of(g.root->unet()->dim_mults()->data() + 1), &three, sizeof three, ": expected 24 x ");
  refused(offset_of(g.root->unet()->layout()->c_str()), "T", 1, "unet.layout: expected");
  // Truncated and foreign generator files are refused with a clear message.
  GeneratorInfo bad;
  CHECK(std::string(load_generator(file.words.data(), file.size - 1, &bad).what()).find("truncated") !=
        std::string::npos);
  File policy(dir + "/export/policy.tdgrp");
  CHECK(std::string(load_generator(policy.words.data(), policy.size, &bad).what())
            .find("not a tdgr generator") != std::string::npos);
}

TEST_CASE(
    "export: a PackNet run's policy carries its masks, and the runtime acts for each task as the trainer "
    "evaluated it") {
  const std::string dir = std::string(TDGR_TEST_TMP) + "/export/packnet";
  const RunConfig cfg = smoke("packnet");
  fs::remove_all(dir);
  const json::Value metrics = to_json(run_training(cfg, RunOptions{dir, false, true, 0}));
  File file(dir + "/export/policy.tdgrp");
  PolicyModel model;
  const Status s = load_policy(file.words.data(), file.size, &model);
  REQUIRE_MESSAGE(s.ok(), s.what());
  REQUIRE(model.masked());
  CHECK(model.root->schema_version() == kMaskedPolicySchemaVersion);
  for (int t = 0; t < task_count(); ++t) CHECK(model.owner_limit(t) == t);  // CW10: task t learnt at stage t

  // The trainer's forward on the final checkpoint's learner and masks, as its evaluation runs it.
  const CheckpointData ck = load_checkpoint(dir + "/checkpoints/stage-010.tdgrc");
  LearnerConfig lc;
  lc.hidden = cfg.learner.hidden;
  Learner learner(lc, 0);
  PackNetMasks masks;
  for (const ModelState& m : ck.models)
    if (m.name == "learner") restore_model(m, learner.params(), nullptr, "ck");
  masks.load_state(ck.models, "ck");
  const PolicyMasks pm = masks.policy_masks();
  const MlpView trainer_view = with_masks(learner.view(), pm);
  std::vector<float> scratch(trainer_view.scratch_floats()), ours(4), theirs(4);
  std::vector<std::uint64_t> arena_words(1 << 12);
  for (int t = 0; t < task_count(); ++t) {
    Status st;
    auto task = create_task(task_entry(t).info.name, &st);
    REQUIRE(task);
    InferencePlan ip;
    REQUIRE(plan_policy_inference(model, &ip).ok());
    REQUIRE(ip.arena_bytes <= arena_words.size() * 8 - 64);
    auto* base = reinterpret_cast<unsigned char*>(arena_words.data());
    base += (64 - reinterpret_cast<std::uintptr_t>(base) % 64) % 64;
    PolicyInference inference;
    REQUIRE(inference.init(model, base, ip.arena_bytes).ok());
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      task->reset(seed);
      float in[kInputDim];
      task->learner_input(in);
      mlp_forward(trainer_view, in, ours.data(), scratch.data(), pm.task_owner_limit[static_cast<size_t>(t)]);
      REQUIRE(inference.act(t, in, theirs.data()));
      for (int k = 0; k < 4; ++k)
        CHECK(theirs[static_cast<size_t>(k)] == std::clamp(ours[static_cast<size_t>(k)], -1.0f, 1.0f));
    }
  }
  // the masks change what an earlier task computes: hammer (stage 0) without the nine later stages
  std::vector<float> x(49, 0.2f), a(4), b(4);
  mlp_forward(trainer_view, x.data(), a.data(), scratch.data(), 0);
  mlp_forward(learner.view(), x.data(), b.data(), scratch.data());
  CHECK(a != b);
  CHECK(metrics.at("complete").as_bool());
}

TEST_CASE(
    "export: a GAN run exports its WGAN-GP generator (schema_version 2), checked tensor by tensor on load") {
  const std::string dir = std::string(TDGR_TEST_TMP) + "/export/tdgr-gan";
  fs::remove_all(dir);
  RunConfig cfg = smoke("tdgr");
  cfg.replay.generator = GeneratorFamily::Gan;
  run_training(cfg, RunOptions{dir, false, true, 2});
  ExportOptions eo;
  eo.run_dir = dir;
  eo.quiet = true;
  const ExportResult er = export_run(eo);
  File file(dir + "/export/generator.tdgrg");
  GeneratorInfo g;
  const Status s = load_generator(file.words.data(), file.size, &g);
  REQUIRE_MESSAGE(s.ok(), s.what());
  CHECK(g.root->schema_version() == kGanGeneratorSchemaVersion);
  CHECK(g.root->architecture()->str() == "wgan_gp");
  REQUIRE(g.root->gan());
  CHECK(g.root->gan()->time_conditioned());
  CHECK(g.root->gan()->bn_eps() == doctest::Approx(0.8));
  CHECK(g.root->unet() == nullptr);
  CHECK(g.num_params == er.generator_params);
  for (unsigned k = 0; k < 10; ++k) CHECK((g.root->max_trajectory_length()->Get(k) > 0) == (k < 2));
  CHECK(g.root->training_steps() == cfg.replay.gen_warmup_steps + 2 * cfg.replay.gen_steps);  // critic steps

  // Well-formed but wrong: a renamed tensor, a negative running variance, a foreign architecture.
  auto offset_of = [&](const void* p) { return offset_in(file, p); };
  auto refused = [&](std::ptrdiff_t at, const void* bytes, std::size_t n, const std::string& message) {
    const std::string what = generator_refusal(file, at, bytes, n);
    CHECK_MESSAGE(what.find(message) != std::string::npos, what);
  };
  const auto* ws = g.root->weights();
  refused(offset_of(ws->Get(2)->name()->c_str() + 10), "X", 1,
          "weights[2]: expected 'generator.1.linear.weight'");
  const fb::GeneratorTensor* var = ws->Get(ws->size() - 1);
  REQUIRE(var->name()->str() == "generator.3.norm.running_var");
  const float negative = -1.0f;
  refused(offset_of(var->data()->data() + 5), &negative, sizeof negative, "a variance must be non-negative");
  refused(offset_of(g.root->architecture()->c_str() + 6), "q", 1, "architecture: expected 'wgan_gp'");
}
