// tdgr-run: run a controller on CW10 tasks through the runtime's control loop and report the results.
//   tdgr-run --tasks cw10 --controller expert --episodes 100     the scripted experts
//   tdgr-run --model policy.tdgrp --task push --episodes 100     an exported policy, in fixed memory
//   tdgr-run inspect MODEL [--json]                                what a model file holds and needs
//   tdgr-run embed MODEL --name NAME --out DIR                     a policy as C source (flash data)
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "schema/generator_generated.h"
#include "schema/policy_generated.h"
#include "tdgr/control_loop.hpp"
#include "tdgr/generator_file.hpp"
#include "tdgr/model_file.hpp"
#include "tdgr/model_source.hpp"
#include "tdgr/policy_loop.hpp"
#include "tdgr/policy_model.hpp"
#include "tdgr/process_memory.hpp"
#include "tdgr/realtime.hpp"
#include "tdgr/rng.hpp"
#include "tdgr/task_registry.hpp"
#include "tdgr/version.hpp"

namespace {

struct Options {
  std::vector<std::string> tasks;
  std::string controller = "expert";
  std::string model;
  int episodes = 100;
  int max_steps = 200;
  std::uint64_t seed = 1;
  bool seed_given = false;
  double deadline_us = 0;
  bool realtime = false;
  bool allow_faults = false;
  // the first observation's previous frame (tdgr/reset_obs.hpp); empty: the policy's, else fresh
  std::string reset_obs;
  // --realtime's start-up (tdgr/realtime.hpp) and pacing
  int cpu = -1;
  int fifo_priority = 0;
  bool no_mlock = false;
  double spin_us = 500;  // the weights' warm-up read (3.3 MB from DRAM: ~120 us) and a margin
  bool no_warm = false;
  int warmup_episodes = -1;  // -1: one with --realtime, none otherwise
};

// --reset-obs, else the mode the policy's trainer evaluated with (`fallback`; fresh for the experts).
tdgr::ResetObs reset_obs_of(const Options& opt, tdgr::ResetObs fallback = tdgr::ResetObs::fresh) {
  tdgr::ResetObs mode = fallback;
  if (!opt.reset_obs.empty()) tdgr::parse_reset_obs(opt.reset_obs.c_str(), &mode);  // checked by the flag
  return mode;
}

struct AlignedFree {
  void operator()(void* p) const { std::free(p); }
};
using Block = std::unique_ptr<void, AlignedFree>;

// One block for the whole program's model buffer or arena, 64-byte aligned.
Block reserve(std::size_t bytes) {
  const std::size_t n = (bytes + tdgr::kArenaAlignment - 1) / tdgr::kArenaAlignment * tdgr::kArenaAlignment;
  return Block(std::aligned_alloc(tdgr::kArenaAlignment, n ? n : tdgr::kArenaAlignment));
}

int fail(const std::string& what) {
  std::fprintf(stderr, "tdgr-run: error: %s\n", what.c_str());
  return 1;
}

bool resolve_tasks(const std::vector<std::string>& names, std::vector<const tdgr::TaskEntry*>* entries) {
  for (const std::string& name : names) {
    if (name == "cw10") {
      for (int i = 0; i < tdgr::task_count(); ++i) entries->push_back(&tdgr::task_entry(i));
      continue;
    }
    const tdgr::TaskEntry* e = tdgr::find_task(name);
    if (!e) {
      std::fprintf(stderr, "tdgr-run: error: --task: unknown task '%s'; valid tasks: %s, or cw10\n",
                   name.c_str(), tdgr::task_names().c_str());
      return false;
    }
    entries->push_back(e);
  }
  return true;
}

// Reads a model file into one aligned block the program owns.
// policy_only: --model (a policy); otherwise inspect (a policy or a generator).
tdgr::Status read_model(const std::string& path, Block* block, std::size_t* size, bool policy_only) {
  tdgr::Status s = tdgr::file_size(path.c_str(), size);
  if (!s) return s;
  static const char* const kIdentifiers[] = {"TDGP", "TDGG"};  // policy, generator
  // before a buffer for the whole file is reserved
  s = tdgr::check_model_header(path.c_str(), *size, kIdentifiers, policy_only ? 1 : 2,
                               policy_only ? "policy" : "policy or generator");
  if (!s) return s;
  *block = reserve(*size);
  if (!*block)
    return tdgr::Status::error(tdgr::StatusCode::io_error, "%s: cannot reserve %zu bytes", path.c_str(),
                               *size);
  return tdgr::read_file_into(path.c_str(), block->get(), *size, size);
}

int run_experts(const Options& opt, const std::vector<const tdgr::TaskEntry*>& entries) {
  std::printf("%-18s %8s %9s %5s %5s %7s %12s\n", "task", "success", "mean len", "min", "max", "faults",
              "env steps/s");
  double success_sum = 0;
  for (const tdgr::TaskEntry* e : entries) {
    tdgr::Status status;
    auto task = e->create(e->info, &status);
    if (!task) return fail(status.what());
    task->set_reset_obs(reset_obs_of(opt));
    tdgr::ExpertController controller(e->expert);
    tdgr::EpisodeOptions eo;
    eo.max_steps = opt.max_steps;
    int successes = 0, faults = 0, min_len = opt.max_steps, max_len = 0;
    long steps = 0, success_steps = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int ep = 0; ep < opt.episodes; ++ep) {
      const std::uint64_t seed = tdgr::derive_seed(tdgr::derive_seed(opt.seed, "eval"), ep);
      const tdgr::EpisodeResult r = tdgr::run_episode(*task, controller, seed, eo);
      steps += r.steps;
      faults += r.faults != 0;
      if (r.success) {
        ++successes;
        success_steps += r.steps;
        min_len = std::min(min_len, r.steps);
        max_len = std::max(max_len, r.steps);
      }
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rate = opt.episodes ? double(successes) / opt.episodes : 0.0;
    success_sum += rate;
    std::printf("%-18s %8.3f %9.1f %5d %5d %7d %12.0f\n", e->info.name, rate,
                successes ? double(success_steps) / successes : 0.0, successes ? min_len : 0, max_len, faults,
                secs > 0 ? steps / secs : 0.0);
    std::fflush(stdout);
  }
  if (entries.size() > 1) std::printf("%-18s %8.3f\n", "average", success_sum / entries.size());
  return 0;
}

void print_checksum(const tdgr::ChecksumCheck& c) {
  char line[96];
  tdgr::describe_checksum(c, line, sizeof line);
  std::printf("  checksum %s\n", line);
}

void print_policy_header(const std::string& path, const tdgr::PolicyModel& m) {
  std::printf("policy %s: %s, %d layers, %lld parameters, %zu weight bytes, file %zu bytes\n", path.c_str(),
              m.producer(), m.mlp.num_layers, m.num_params, m.weight_bytes, m.file_bytes);
  print_checksum(m.checksum);
  if (const tdgr::fb::Provenance* p = m.root->provenance())
    std::printf("  from %s: %s %s (preset %s, seed %llu, --reset-obs %s), stage %u%s%s%s\n",
                p->run_dir() ? p->run_dir()->c_str() : "?", p->benchmark() ? p->benchmark()->c_str() : "?",
                p->method() ? p->method()->c_str() : "?", p->preset() ? p->preset()->c_str() : "?",
                static_cast<unsigned long long>(p->run_seed()), tdgr::reset_obs_name(m.reset_obs), p->stage(),
                p->stage_name() ? " (" : "", p->stage_name() ? p->stage_name()->c_str() : "",
                p->stage_name() ? ")" : "");
}

struct TaskRun {
  const char* name;
  double rate = 0, trainer = -1, mean_len = 0;
  tdgr::FaultCounts faults;
  tdgr::RunPlan plan;
  std::size_t arena_used = 0;
  long stack_used = 0, stack_size = 0;
  tdgr::LatencySummary policy, step;
  double deadline_us = 0;
};

// The run's verdict on its faults: a non-finite policy output or a MuJoCo fault (and, with --realtime,
// a deadline miss or an overrun, where the period is a contract; without it a shared machine's
// scheduler can stall a step) ends tdgr-run with exit 3 unless --allow-faults. Saturation is reported,
// never fatal: the clip box is part of the design.
int fault_exit(const Options& opt, const std::vector<TaskRun>& runs) {
  tdgr::FaultCounts all;
  long steps = 0;
  for (const TaskRun& r : runs) {
    all += r.faults;
    steps += r.policy.total;
  }
  std::printf(
      "\nfaults: %ld non-finite policy outputs (replaced by the last safe action), %ld episodes ended by "
      "MuJoCo (bad acceleration %ld, contact buffer %ld, constraint buffer %ld, bad state %ld), %ld deadline "
      "misses, %ld realtime overruns; %ld of %ld actions saturated (clipped)\n",
      all.non_finite_action, all.faulted_episodes, all.bad_qacc, all.contact_full, all.constraint_full,
      all.bad_state, all.deadline_misses, all.overruns, all.saturated_actions, steps);
  const long fatal =
      all.non_finite_action + all.faulted_episodes + (opt.realtime ? all.deadline_misses + all.overruns : 0);
  if (fatal == 0 || opt.allow_faults) return 0;
  std::fprintf(stderr,
               "tdgr-run: error: %s: the run ended with %ld faults (see above; --allow-faults to exit 0)\n",
               opt.model.c_str(), fatal);
  return 3;
}

int run_model(const Options& opt, const std::vector<const tdgr::TaskEntry*>& entries) {
  // Start-up: every reservation happens here, before the first episode.
  Block file;
  std::size_t size = 0;
  tdgr::Status s = read_model(opt.model, &file, &size, true);
  if (!s) return fail(s.what());
  tdgr::PolicyModel model;
  s = tdgr::load_policy(file.get(), size, &model);
  if (!s) return fail(opt.model + ": " + s.what());
  std::uint64_t seed = opt.seed;
  if (!opt.seed_given && model.root->provenance()) seed = model.root->provenance()->run_seed();
  const tdgr::ResetObs reset_obs = reset_obs_of(opt, model.reset_obs);
  print_policy_header(opt.model, model);
  std::printf(
      "  %d episodes per task, at most %d steps, evaluation seed %llu (the trainer's seeds), "
      "--reset-obs %s (%s)\n\n",
      opt.episodes, opt.max_steps, static_cast<unsigned long long>(seed), tdgr::reset_obs_name(reset_obs),
      opt.reset_obs.empty()          ? "the trainer's"
      : reset_obs == model.reset_obs ? "given, the trainer's"
                                     : "given; the trainer evaluated with the other");

  tdgr::LoopOptions lo;
  lo.max_steps = opt.max_steps;
  lo.latency_capacity = static_cast<std::size_t>(opt.episodes) * static_cast<std::size_t>(opt.max_steps);
  if (lo.latency_capacity > 1000000) lo.latency_capacity = 1000000;
  lo.deadline_s = opt.deadline_us * 1e-6;
  lo.realtime = opt.realtime;
  lo.spin_s = opt.spin_us * 1e-6;
  lo.warm_weights = opt.realtime && !opt.no_warm;
  const int warmup = opt.warmup_episodes >= 0 ? opt.warmup_episodes : (opt.realtime ? 1 : 0);

  // --realtime: this thread pinned, memory locked, stack pre-faulted, before any episode
  tdgr::RealtimeSetup rt;
  if (opt.realtime) {
    tdgr::RealtimeRequest req;
    req.cpu = opt.cpu;
    req.lock_memory = !opt.no_mlock;
    req.fifo_priority = opt.fifo_priority;
    rt = tdgr::prepare_realtime(req);
    std::printf("realtime start-up:\n");
    for (const std::string& line : tdgr::describe(rt)) std::printf("%s\n", line.c_str());
    if (!opt.no_mlock) {
      const std::string e = tdgr::prefault_and_lock(file.get(), size, rt.locked_all);
      std::printf("  model file pre-faulted%s%s\n", e.empty() ? " and locked" : ", not locked: ", e.c_str());
    }
    std::printf(
        "  %d warm-up episode(s) per task, not counted; the last %.0f us before each tick spent %s\n\n",
        warmup, opt.spin_us, lo.warm_weights ? "reading the weights, then spinning" : "spinning");
  }

  std::vector<TaskRun> runs;
  runs.reserve(entries.size());
  std::printf("%-18s %8s %8s %9s %9s %7s %7s %6s\n", "task", "success", "trainer", "mean len", "nonfinite",
              "mujoco", "misses", "sat %");
  double sum = 0, trainer_sum = 0;
  int trainer_n = 0;
  for (const tdgr::TaskEntry* e : entries) {
    if (model.task_index(e->info.name) < 0)
      return fail(opt.model + ": the policy was not trained on task '" + e->info.name + "'");
    tdgr::Status st;
    auto task = e->create(e->info, &st);
    if (!task) return fail(st.what());
    task->set_reset_obs(reset_obs);
    TaskRun r;
    r.name = e->info.name;
    st = tdgr::plan_policy_run(model, task->model(), lo, &r.plan);
    if (!st) return fail(st.what());
    Block arena = reserve(r.plan.arena_bytes);
    if (!arena) return fail("cannot reserve the arena");
    tdgr::PolicyLoop loop;
    st = loop.init(model, *task, lo, arena.get(), r.plan.arena_bytes);
    if (!st) return fail(st.what());
    if (opt.realtime && !opt.no_mlock) {  // what the loop touches: its arena, MuJoCo's model and data
      const mjModel* mm = task->model();
      const mjData* md = task->data();
      for (const auto& [p, n] : {std::pair<void*, std::size_t>{arena.get(), r.plan.arena_bytes},
                                 {mm->buffer, static_cast<std::size_t>(mm->nbuffer)},
                                 {md->buffer, static_cast<std::size_t>(md->nbuffer)},
                                 {md->stack, static_cast<std::size_t>(md->nstack) * sizeof(mjtNum)}}) {
        const std::string e = tdgr::prefault_and_lock(p, n, rt.locked_all);
        if (!e.empty()) std::printf("  %s: a region of %zu bytes not locked: %s\n", r.name, n, e.c_str());
      }
    }
    // Warm-up: the caches, the branch predictors and the lazily bound library calls, then counting starts
    for (int ep = 0; ep < warmup; ++ep) loop.run_episode(tdgr::policy_episode_seed(seed, e->info.name, ep));
    loop.reset_stats();
    task->forget_previous_episode();  // --reset-obs metaworld: counted episodes start as on a new task
    // The loop: nothing below allocates until the episodes are done.
    int successes = 0;
    long success_steps = 0;
    for (int ep = 0; ep < opt.episodes; ++ep) {
      const tdgr::EpisodeResult er = loop.run_episode(tdgr::policy_episode_seed(seed, e->info.name, ep));
      if (er.success) {
        ++successes;
        success_steps += er.steps;
      }
    }
    r.rate = double(successes) / opt.episodes;
    r.mean_len = successes ? double(success_steps) / successes : 0;
    r.trainer = model.trainer_success(model.task_index(e->info.name));
    r.faults = loop.faults();
    r.arena_used = loop.arena().high_water();
    r.stack_used = task->data()->maxuse_stack;
    r.stack_size = task->data()->nstack;
    r.policy = loop.policy_latency();
    r.step = loop.step_latency();
    r.deadline_us = loop.deadline_s() * 1e6;
    sum += r.rate;
    char trainer[16] = "-";
    if (r.trainer >= 0) {
      std::snprintf(trainer, sizeof trainer, "%.3f", r.trainer);
      trainer_sum += r.trainer;
      ++trainer_n;
    }
    const double sat = r.policy.total ? 100.0 * r.faults.saturated_actions / r.policy.total : 0.0;
    std::printf("%-18s %8.3f %8s %9.1f %9ld %7ld %7ld %6.1f\n", r.name, r.rate, trainer, r.mean_len,
                r.faults.non_finite_action, r.faults.faulted_episodes, r.faults.deadline_misses, sat);
    std::fflush(stdout);
    runs.push_back(r);
  }
  if (runs.size() > 1) {
    std::printf("%-18s %8.3f", "average", sum / runs.size());
    if (trainer_n == static_cast<int>(runs.size())) std::printf(" %8.3f", trainer_sum / trainer_n);
    std::printf("\n");
  }

  std::printf("\nmemory (bytes)     %10s %10s %10s %10s %14s %12s\n", "arena plan", "arena used",
              "MuJoCo mdl", "MuJoCo data", "stack used", "total plan");
  for (const TaskRun& r : runs)
    std::printf("%-18s %10zu %10zu %10zu %11zu %7ld/%-6ld %12zu\n", r.name, r.plan.arena_bytes, r.arena_used,
                r.plan.mujoco.model_bytes, r.plan.mujoco.data_bytes, r.stack_used * 8, r.stack_size * 8,
                r.plan.total());
  std::printf(
      "  total plan = arena + model file (%zu, weights used in place) + MuJoCo model + data + loop object "
      "(%zu); peak resident %lld\n",
      model.file_bytes, sizeof(tdgr::PolicyLoop), tdgr::peak_rss_bytes());

  std::printf("\nlatency (us)       %8s %8s %8s %8s %8s %8s %10s\n", "steps", "p50", "p99", "p99.9", "max",
              "mean", "misses");
  for (TaskRun& r : runs) {
    std::printf("%-18s %8ld %8.1f %8.1f %8.1f %8.1f %8.1f %10ld\n", r.name, r.policy.total, r.policy.p50_us,
                r.policy.p99_us, r.policy.p999_us, r.policy.max_us, r.policy.mean_us,
                r.policy.deadline_misses);
    std::printf("%-18s %8ld %8.1f %8.1f %8.1f %8.1f %8.1f\n", "  + physics", r.step.total, r.step.p50_us,
                r.step.p99_us, r.step.p999_us, r.step.max_us, r.step.mean_us);
  }
  if (opt.realtime)
    for (const TaskRun& r : runs)
      std::printf("%-18s realtime overruns (step longer than the period): %ld\n", r.name, r.faults.overruns);
  if (!runs.empty())
    std::printf(
        "  policy = observation -> action; + physics = with the %d MuJoCo steps; misses: policy above the "
        "%.0f us deadline\n",
        tdgr::kSubsteps, runs[0].deadline_us);
  if (opt.realtime && !runs.empty()) {
    // what the machine itself does to work of the policy's length, on this same thread
    const double us = runs[0].policy.p50_us;
    const tdgr::JitterProbe j = tdgr::probe_platform_jitter(us, 4000);
    std::printf(
        "  the platform's own jitter at %.0f us (a register-only computation, 4000 calls on this thread): "
        "p50 "
        "%.1f, p99 %.1f (%.2fx p50), max %.1f\n",
        us, j.p50_us, j.p99_us, j.p50_us > 0 ? j.p99_us / j.p50_us : 0.0, j.max_us);
  }
  return fault_exit(opt, runs);
}

void print_lengths(const tdgr::fb::Generator* r) {
  std::printf("  longest trajectory per task:");
  for (flatbuffers::uoffset_t i = 0; i < r->tasks()->size(); ++i)
    std::printf(" %s %u", r->tasks()->Get(i)->c_str(), r->max_trajectory_length()->Get(i));
  std::printf("\n");
}

// PackNet's ownership masks: the share of the weights each stage owns, and the share each task acts with.
void print_masks(const tdgr::PolicyModel& m) {
  std::vector<long long> owned(256, 0);
  long long all = 0;
  for (int i = 0; i < m.mlp.num_layers; ++i) {
    const tdgr::DenseLayerView& l = m.mlp.layers[i];
    const long long n = static_cast<long long>(l.in) * l.out;
    for (long long j = 0; j < n; ++j) ++owned[l.owner[j]];
    all += n;
  }
  auto pct = [all](long long n) {
    return all ? 100.0 * static_cast<double>(n) / static_cast<double>(all) : 0.0;
  };
  std::printf("  ownership masks (PackNet; biases belong to every task): %.1f %% of the weights free\n",
              pct(owned[tdgr::kUnownedWeight]));
  std::printf("  %-18s %8s %10s %10s\n", "task", "stages", "owns %", "acts with %");
  for (int k = 0; k < m.num_tasks; ++k) {
    const int limit = m.owner_limit(k);
    long long acts = 0;
    for (int st = 0; st <= limit; ++st) acts += owned[static_cast<size_t>(st)];
    char stages[16];
    std::snprintf(stages, sizeof stages, "0-%d", limit);
    std::printf("  %-18s %8s %10.1f %10.1f\n", m.task_name(k), stages, pct(owned[static_cast<size_t>(limit)]),
                pct(acts));
  }
}

// A model file read and verified for `inspect`, a generator or a policy, whichever it is.
struct InspectedFile {
  Block file;
  std::size_t size = 0;
  bool is_generator = false;
  tdgr::GeneratorInfo generator;  // when is_generator
  tdgr::PolicyModel policy;       // otherwise
};

// The error line, or "" when the file loaded.
std::string load_inspected(const std::string& path, InspectedFile* f) {
  tdgr::Status s = read_model(path, &f->file, &f->size, false);
  if (!s) return s.what();
  const auto* bytes = static_cast<const std::uint8_t*>(f->file.get());
  f->is_generator = f->size >= 12 && tdgr::fb::SizePrefixedGeneratorBufferHasIdentifier(bytes);
  s = f->is_generator ? tdgr::load_generator(f->file.get(), f->size, &f->generator)
                      : tdgr::load_policy(f->file.get(), f->size, &f->policy);
  return s ? std::string() : path + ": " + s.what();
}

int inspect(const std::string& path) {
  InspectedFile f;
  const std::string error = load_inspected(path, &f);
  if (!error.empty()) return fail(error);
  if (f.is_generator) {
    const tdgr::GeneratorInfo& g = f.generator;
    const tdgr::fb::Generator* r = g.root;
    std::printf("generator %s: %s, %s, %lld parameters in %d tensors, %zu weight bytes, file %zu bytes\n",
                path.c_str(), r->producer() ? r->producer()->c_str() : "", r->architecture()->c_str(),
                g.num_params, g.num_tensors, g.weight_bytes, f.size);
    print_checksum(g.checksum);
    if (const tdgr::fb::GanConfig* c = r->gan()) {  // WGAN-GP (schema_version 2): no U-net, no schedule
      std::printf("  WGAN-GP generator: z %u, one-hot %u, hidden", c->noise_dim(), c->cond_channels());
      for (auto h : *c->hidden()) std::printf(" %u", h);
      std::printf(" -> %u (tanh), BatchNorm eps %g, LeakyReLU %g, trajectory time %s; %lld critic steps\n",
                  c->state_channels(), c->bn_eps(), c->leaky_slope(), c->time_conditioned() ? "yes" : "no",
                  static_cast<long long>(r->training_steps()));
      print_lengths(r);
      return 0;
    }
    const tdgr::fb::UnetConfig* u = r->unet();
    std::printf("  U-net %s: H %u, dim %u, mults", u->layout() ? u->layout()->c_str() : "", u->horizon(),
                u->dim());
    for (auto m : *u->dim_mults()) std::printf(" %u", m);
    std::printf(", attention %s, trajectory time %s\n", u->attention() ? "yes" : "no",
                u->traj_time() ? "yes" : "no");
    const tdgr::fb::Schedule* sc = r->schedule();
    std::printf("  schedule %s, T %u, %s prediction, loss %s, sampler %s",
                sc->kind() ? sc->kind()->c_str() : "", sc->timesteps(),
                sc->prediction() ? sc->prediction()->c_str() : "", sc->loss() ? sc->loss()->c_str() : "",
                sc->sampler() ? sc->sampler()->c_str() : "");
    if (sc->sampler() && std::strcmp(sc->sampler()->c_str(), "ddim") == 0)
      std::printf(" (%u steps)", sc->ddim_steps());
    std::printf("; %lld training steps, EMA %.3f\n", static_cast<long long>(r->training_steps()),
                r->ema_decay());
    print_lengths(r);
    return 0;
  }
  const tdgr::PolicyModel& m = f.policy;
  print_policy_header(path, m);
  std::printf("  input %d (observation %d, one-hot of %d tasks at %d) -> action %d%s%s\n", m.input_dim(),
              m.obs_dim, m.num_tasks, m.onehot_offset, m.action_dim, m.action_low ? ", clipped" : "",
              m.input_scale ? ", input normalised" : "");
  for (int i = 0; i < m.mlp.num_layers; ++i) {
    static const char* names[] = {"linear", "relu", "tanh"};
    const tdgr::DenseLayerView& l = m.mlp.layers[i];
    std::printf("  layer %d: %d -> %d, %s%s\n", i, l.in, l.out, names[static_cast<int>(l.activation)],
                l.quantized() ? ", int8 weights (a scale a row)" : "");
  }
  if (m.masked()) print_masks(m);
  // Inference alone (tdgr/policy_inference.hpp): what a target without MuJoCo reserves. Its bytes do
  // not depend on the target (float32 activations at 64-byte offsets), so this host's numbers hold there.
  tdgr::InferencePlan ip;
  tdgr::Status s = tdgr::plan_policy_inference(m, &ip);
  if (!s) return fail(s.what());
  std::printf("\nplan for inference alone (the runtime core; the same bytes on every target)\n");
  std::printf("  model buffer %zu bytes, aligned to %zu (64 puts the weight rows on cache lines)\n",
              ip.model_bytes, ip.model_alignment);
  std::printf("  arena %zu bytes, aligned to %zu:", ip.arena_bytes, ip.arena_alignment);
  for (int p = 0; p < ip.num_parts; ++p)
    std::printf("%s %s %zu at %zu", p ? "," : "", ip.parts[p].tag, ip.parts[p].bytes, ip.parts[p].offset);
  std::printf(
      "\n  static storage: alignas(64) unsigned char model[%zu]; alignas(64) unsigned char arena[%zu];\n",
      ip.model_bytes, ip.arena_bytes);

  tdgr::LoopOptions lo;
  lo.latency_capacity = 100 * static_cast<std::size_t>(lo.max_steps);
  std::printf("\nplan for the control loop (bytes; the arena aligned to %zu, latency rings for %zu steps)\n",
              tdgr::kArenaAlignment, lo.latency_capacity);
  std::printf("%-18s %8s %8s %8s %10s %10s %10s %10s\n", "task", "trainer", "arena", "of which", "model file",
              "MuJoCo mdl", "MuJoCo data", "total");
  for (int i = 0; i < tdgr::task_count(); ++i) {
    const tdgr::TaskEntry& e = tdgr::task_entry(i);
    const int k = m.task_index(e.info.name);
    if (k < 0) continue;
    // The scene is compiled to know MuJoCo's sizes; no mjData is made.
    char err[512] = {0};
    char scene[1024];
    std::snprintf(scene, sizeof scene, "%s/%s", tdgr::models_dir(), e.info.scene_file);
    tdgr::install_mujoco_handlers();
    mjModel* mm = mj_loadXML(scene, nullptr, err, sizeof err);
    if (!mm) return fail(std::string(scene) + ": " + err);
    tdgr::RunPlan plan;
    s = tdgr::plan_policy_run(m, mm, lo, &plan);
    mj_deleteModel(mm);
    if (!s) return fail(s.what());
    char trainer[16] = "-";
    if (m.trainer_success(k) >= 0) std::snprintf(trainer, sizeof trainer, "%.3f", m.trainer_success(k));
    std::size_t activations = 0;
    for (int p = 0; p < plan.num_parts; ++p)
      if (std::strncmp(plan.parts[p].tag, "activations", 11) == 0) activations += plan.parts[p].bytes;
    std::printf("%-18s %8s %8zu %8zu %10zu %10zu %10zu %10zu\n", e.info.name, trainer, plan.arena_bytes,
                activations, plan.model_file_bytes, plan.mujoco.model_bytes, plan.mujoco.data_bytes,
                plan.total());
  }
  std::printf("  arena = latency rings + activations (\"of which\"); total adds the loop object (%zu)\n",
              sizeof(tdgr::PolicyLoop));
  return 0;
}

// JSON for tools: the string with quotes and escapes.
std::string json_string(const char* text) {
  std::string out = "\"";
  for (const char* p = text ? text : ""; *p; ++p) {
    const unsigned char c = static_cast<unsigned char>(*p);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", c);
      out += esc;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

const char* checksum_state(const tdgr::ChecksumCheck& c) {
  return c.state == tdgr::ChecksumCheck::verified   ? "verified"
         : c.state == tdgr::ChecksumCheck::mismatch ? "mismatch"
                                                    : "absent";
}

// `inspect --json`: what a tool needs to size and place a model, one JSON object on stdout.
int inspect_json(const std::string& path) {
  InspectedFile f;
  const std::string error = load_inspected(path, &f);
  if (!error.empty()) return fail(error);
  if (f.is_generator) {
    const tdgr::GeneratorInfo& g = f.generator;
    std::printf(
        "{\"kind\": \"generator\", \"file\": %s, \"file_bytes\": %zu, \"checksum\": \"%s\", "
        "\"producer\": %s, \"architecture\": %s, \"parameters\": %lld, \"tensors\": %d, "
        "\"weight_bytes\": %zu}\n",
        json_string(path.c_str()).c_str(), f.size, checksum_state(g.checksum),
        json_string(g.root->producer() ? g.root->producer()->c_str() : "").c_str(),
        json_string(g.root->architecture() ? g.root->architecture()->c_str() : "").c_str(), g.num_params,
        g.num_tensors, g.weight_bytes);
    return 0;
  }
  const tdgr::PolicyModel& m = f.policy;
  tdgr::InferencePlan ip;
  tdgr::Status s = tdgr::plan_policy_inference(m, &ip);
  if (!s) return fail(s.what());
  std::string out = "{\"kind\": \"policy\", \"file\": " + json_string(path.c_str());
  char buf[512];
  std::snprintf(buf, sizeof buf,
                ", \"file_bytes\": %zu, \"checksum\": \"%s\", \"producer\": %s, \"parameters\": %lld, "
                "\"weight_bytes\": %zu, \"obs_dim\": %d, \"action_dim\": %d, \"input_dim\": %d, "
                "\"clipped\": %s, \"masked\": %s, \"reset_obs\": \"%s\"",
                f.size, checksum_state(m.checksum), json_string(m.producer()).c_str(), m.num_params,
                m.weight_bytes, m.obs_dim, m.action_dim, m.input_dim(), m.action_low ? "true" : "false",
                m.masked() ? "true" : "false", tdgr::reset_obs_name(m.reset_obs));
  out += buf;
  out += ", \"tasks\": [";
  for (int i = 0; i < m.num_tasks; ++i) out += (i ? ", " : "") + json_string(m.task_name(i));
  out += "], \"layers\": [";
  for (int i = 0; i < m.mlp.num_layers; ++i) {
    static const char* names[] = {"linear", "relu", "tanh"};
    const tdgr::DenseLayerView& l = m.mlp.layers[i];
    std::snprintf(buf, sizeof buf, "%s{\"in\": %d, \"out\": %d, \"activation\": \"%s\", \"weights\": \"%s\"}",
                  i ? ", " : "", l.in, l.out, names[static_cast<int>(l.activation)],
                  l.quantized() ? "int8" : "float32");
    out += buf;
  }
  std::snprintf(buf, sizeof buf,
                "], \"inference\": {\"model_bytes\": %zu, \"model_alignment\": %zu, \"arena_bytes\": %zu, "
                "\"arena_alignment\": %zu, \"parts\": [",
                ip.model_bytes, ip.model_alignment, ip.arena_bytes, ip.arena_alignment);
  out += buf;
  for (int p = 0; p < ip.num_parts; ++p) {
    std::snprintf(buf, sizeof buf, "%s{\"tag\": %s, \"offset\": %zu, \"bytes\": %zu}", p ? ", " : "",
                  json_string(ip.parts[p].tag).c_str(), ip.parts[p].offset, ip.parts[p].bytes);
    out += buf;
  }
  out += "]}}";
  std::printf("%s\n", out.c_str());
  return 0;
}

int embed(const std::string& path, const std::string& name, const std::string& dir) {
  Block file;
  std::size_t size = 0;
  tdgr::Status s = read_model(path, &file, &size, true);
  if (!s) return fail(s.what());
  s = tdgr::write_model_source(file.get(), size, name.c_str(), dir.c_str(), path.c_str());
  if (!s) return fail(path + ": " + s.what());
  std::printf("%s/%s.h, %s/%s.c: %zu model bytes as flash data\n", dir.c_str(), name.c_str(), dir.c_str(),
              name.c_str(), size);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tdgr-run: run a controller on the CW10 tasks in the fixed-memory runtime"};
  app.set_version_flag("--version", tdgr::version_report("tdgr-run"));
  app.require_subcommand(0, 1);
  Options opt;
  app.add_option("--task,--tasks", opt.tasks, "task names (push, push-v2, ...) or cw10 for all ten; required")
      ->delimiter(',');
  app.add_option("--controller", opt.controller,
                 "who acts: expert (the scripted policy); --model implies policy")
      ->check(CLI::IsMember({"expert", "policy"}));
  app.add_option("--model", opt.model, "an exported policy (.tdgrp) to run in the fixed-memory control loop");
  app.add_option("--episodes", opt.episodes, "episodes per task")->check(CLI::Range(1, 1000000));
  app.add_option("--max-steps", opt.max_steps, "step limit per episode")->check(CLI::Range(1, 100000));
  CLI::Option* seed_opt = app.add_option("--seed", opt.seed,
                                         "seed of the episode placements (--model: default the "
                                         "run seed it was trained with)");
  app.add_option("--deadline-us", opt.deadline_us, "policy compute deadline (default: the control period)")
      ->check(CLI::Range(0.0, 1e9));
  app.add_flag(
      "--realtime", opt.realtime,
      "--model: pace the loop on the wall clock at the control period, with the thread pinned, memory "
      "locked and pre-faulted, a warm-up episode per task");
  app.add_option("--cpu", opt.cpu, "--realtime: the CPU to pin the loop to (default: the last one allowed)")
      ->check(CLI::Range(0, 1023));
  app.add_option(
         "--fifo", opt.fifo_priority,
         "--realtime: run under SCHED_FIFO at this priority (1-99; needs CAP_SYS_NICE or RLIMIT_RTPRIO)")
      ->check(CLI::Range(1, 99));
  app.add_flag("--no-mlock", opt.no_mlock, "--realtime: leave memory unlocked");
  app.add_flag("--no-warm", opt.no_warm,
               "--realtime: do not read the weights into the caches before each tick");
  app.add_option("--spin-us", opt.spin_us, "--realtime: spin this long before each tick instead of sleeping")
      ->check(CLI::Range(0.0, 12500.0))
      ->capture_default_str();
  app.add_option("--warmup-episodes", opt.warmup_episodes,
                 "--model: untimed, uncounted episodes per task before the measured ones (default: 1 with "
                 "--realtime, else 0)")
      ->check(CLI::Range(0, 1000));
  app.add_option("--reset-obs", opt.reset_obs,
                 "the first observation's previous frame: fresh (its current frame) or metaworld (the "
                 "previous episode's last, as Meta-World); default: the mode the policy's trainer "
                 "evaluated with (recorded in the file), fresh for the experts")
      ->check(CLI::IsMember({"fresh", "metaworld"}));
  app.add_flag("--allow-faults", opt.allow_faults,
               "--model: exit 0 even when the run had faults (non-finite outputs, MuJoCo faults; with "
               "--realtime also deadline misses and overruns), which otherwise exit 3");
  std::string inspect_path;
  CLI::App* ins =
      app.add_subcommand("inspect", "verify a model file and print what it holds and the memory plan");
  ins->add_option("MODEL", inspect_path, "a policy (.tdgrp) or generator (.tdgrg) file")->required();
  bool inspect_as_json = false;
  ins->add_flag("--json", inspect_as_json, "one JSON object for tools: sizes, alignments, tasks, layers");
  std::string embed_path, embed_name = "tdgr_policy", embed_dir = ".";
  CLI::App* emb = app.add_subcommand(
      "embed", "write a verified policy as C source (NAME.h with its sizes, NAME.c with the data) for flash");
  emb->add_option("MODEL", embed_path, "a policy (.tdgrp) file")->required();
  emb->add_option("--name", embed_name, "C identifier of the array; the macros use it upper-cased")
      ->capture_default_str();
  emb->add_option("--out", embed_dir, "directory for NAME.h and NAME.c (must exist)")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "tdgr-run: error: %s (see tdgr-run --help)\n", e.what());
    return 2;
  }
  if (*ins) return inspect_as_json ? inspect_json(inspect_path) : inspect(inspect_path);
  if (*emb) return embed(embed_path, embed_name, embed_dir);
  opt.seed_given = seed_opt->count() > 0;
  // Checked after parsing so that an unknown flag is reported first.
  if (opt.tasks.empty()) {
    std::fprintf(stderr, "tdgr-run: error: --task NAME is required (see tdgr-run --help)\n");
    return 2;
  }
  if (opt.controller == "policy" && opt.model.empty()) {
    std::fprintf(stderr, "tdgr-run: error: --controller policy needs --model FILE (see tdgr-run --help)\n");
    return 2;
  }
  std::vector<const tdgr::TaskEntry*> entries;
  if (!resolve_tasks(opt.tasks, &entries)) return 2;
  return opt.model.empty() ? run_experts(opt, entries) : run_model(opt, entries);
}
