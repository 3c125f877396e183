#include "trainer/config_fields.hpp"

#include <cstring>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "tdgr/version.hpp"
#include "trainer/choices.hpp"
#include "trainer/methods/method_registry.hpp"
#include "trainer/replay/window_generator.hpp"

namespace tdgr {

namespace {

json::Value generator_text(const RunConfig& c) {
  const std::optional<GeneratorFamily> g = generator_family(c);
  return g ? json::Value(choice_name(*g)) : json::Value();
}
json::Value version_report_text(const RunConfig&) { return json::Value(version_report("tdgr")); }
json::Value version_text(const RunConfig&) { return json::Value(version()); }

// Sections that runs written before they existed lack altogether; their fields keep RunConfig's
// defaults then. (generative replay came after the first runs, which were finetune and multitask.)
// Sections that runs from before them lack (they then keep RunConfig's defaults).
bool section_may_be_absent(const char* section) {
  return std::strcmp(section, "replay") == 0 || std::strcmp(section, "ewc") == 0 ||
         std::strcmp(section, "packnet") == 0;
}

// The member First of a RunConfig (C: RunConfig or const RunConfig), or the member Second of its section
// First.
template <auto First, auto Second, class C>
decltype(auto) member_of(C& c) {
  if constexpr (std::is_same_v<decltype(Second), std::nullptr_t>)
    return (c.*First);
  else
    return ((c.*First).*Second);
}

template <auto First, auto Second>
using MemberType =
    std::remove_cv_t<std::remove_reference_t<decltype(member_of<First, Second>(std::declval<RunConfig&>()))>>;

template <auto First, auto Second = nullptr>
auto slot() {
  using T = MemberType<First, Second>;
  return Slot<T>{[](const RunConfig& c) -> const T& { return member_of<First, Second>(c); },
                 [](RunConfig& c) -> T& { return member_of<First, Second>(c); }};
}

}  // namespace

template <auto First, auto Second>
ChoiceMember choice_member() {
  using E = MemberType<First, Second>;
  return ChoiceMember{
      [](const RunConfig& c) { return choice_name(member_of<First, Second>(c)); },
      [](RunConfig& c, const std::string& name) { member_of<First, Second>(c) = parse_choice<E>(name); },
      [](const RunConfig& from, RunConfig& to) {
        member_of<First, Second>(to) = member_of<First, Second>(from);
      },
      &choice_names<E>};
}

namespace {

using R = RunConfig;
using F = ConfigField;
using C = FlagCheck;

const std::vector<ConfigField> kFields = {
    F{"", "benchmark", choice_member<&R::benchmark>(), "--benchmark", "benchmark"},
    F{"", "method", slot<&R::method>(), "--method", "continual-learning method", nullptr, C::none, false,
      &method_name_list},
    F{"", "generator", &generator_text},
    F{"", "preset", slot<&R::preset>()},  // tdgr train's --preset picks the base, before any of these flags
    F{"", "seed", slot<&R::seed>(), "--seed", "run seed (learner init, shuffling, evaluation)", nullptr,
      C::unsigned_integer},
    F{"", "threads", slot<&R::threads>(), "--threads", "worker threads", nullptr, C::thread_count},
    F{"data", "path", slot<&R::data, &DataSettings::path>(), "--data",
      "demonstrations (default: collect into the run)"},
    F{"data", "demos_per_task", slot<&R::data, &DataSettings::demos_per_task>(), "--demos-per-task",
      "demonstrations to collect per task"},
    F{"data", "collect_seed", slot<&R::data, &DataSettings::collect_seed>()},
    F{"data", "fnv1a64", slot<&R::data, &DataSettings::fnv1a64>()},
    F{"learner", "hidden", slot<&R::learner, &LearnerSettings::hidden>()},
    F{"learner", "lr", slot<&R::learner, &LearnerSettings::lr>(), "--lr", "learner learning rate"},
    F{"learner", "batch_size", slot<&R::learner, &LearnerSettings::batch_size>(), "--batch-size",
      "learner batch size"},
    F{"learner", "lr_schedule", choice_member<&R::learner, &LearnerSettings::lr_schedule>(), "--lr-schedule",
      "learner lr over each stage (cosine: to 0)", "\"constant\""},
    F{"learner", "epochs_per_stage", slot<&R::learner, &LearnerSettings::epochs_per_stage>(), "--epochs",
      "learner epochs per stage"},
    F{"learner", "multitask_epochs", slot<&R::learner, &LearnerSettings::multitask_epochs>(),
      "--multitask-epochs", "epochs of the multitask learner"},
    F{"learner", "first_stage_epochs", slot<&R::learner, &LearnerSettings::first_stage_epochs>(),
      "--first-stage-epochs", "tdgr, dgr, cril: learner epochs at the first stage (0: --epochs)", "0"},
    F{"ewc", "lambda", slot<&R::ewc, &EwcSettings::lambda>(), "--ewc-lambda",
      "oewc: penalty multiplier (the paper's 100; the reference ran 400)"},
    F{"ewc", "gamma", slot<&R::ewc, &EwcSettings::gamma>(), "--ewc-gamma",
      "oewc: decay of the running Fisher per stage, in [0, 1] (the reference: 0)"},
    F{"packnet", "first_prune", slot<&R::packnet, &PacknetSettings::first_prune>(), "--packnet-first-prune",
      "packnet: share of the free weights pruned after the first stage (the reference: 0.5)"},
    F{"packnet", "prune", slot<&R::packnet, &PacknetSettings::prune>(), "--packnet-prune",
      "packnet: share of the free weights pruned after each later stage (the paper: 0.75)"},
    F{"packnet", "retrain_epochs", slot<&R::packnet, &PacknetSettings::retrain_epochs>(),
      "--packnet-retrain-epochs", "packnet: epochs retraining a stage's kept weights (-1: half of --epochs)"},
    F{"packnet", "eval", choice_member<&R::packnet, &PacknetSettings::eval>(), "--packnet-eval",
      "packnet: the weights a task acts with (task: its stages'; whole: all, the reference's quirk)",
      "\"task\""},
    F{"", "keep_checkpoints", slot<&R::keep_checkpoints>(), "--keep-checkpoints",
      "keep only the N newest stage checkpoints (0: all)", "0"},
    F{"eval", "episodes", slot<&R::eval, &EvalSettings::episodes>(), "--eval-episodes",
      "evaluation episodes per task"},
    F{"eval", "max_steps", slot<&R::eval, &EvalSettings::max_steps>()},
    // runs before the option started every episode fresh
    F{"eval", "reset_obs", choice_member<&R::eval, &EvalSettings::reset_obs>(), "--reset-obs",
      "the first observation's previous frame, in collection and evaluation (metaworld: the previous "
      "episode's last, as Meta-World)",
      "\"fresh\""},
    F{"replay", "ratio", slot<&R::replay, &ReplaySettings::ratio>(), "--replay-ratio",
      "generated share r of the learner's data (tdgr, dgr, cril)"},
    F{"replay", "unet", slot<&R::replay, &ReplaySettings::unet>(), "--unet", "generator U-net layout",
      nullptr, C::none, false, &unet_layout_list},
    F{"replay", "horizon", slot<&R::replay, &ReplaySettings::horizon>(), "--horizon",
      "generator window length H"},
    F{"replay", "gen_steps", slot<&R::replay, &ReplaySettings::gen_steps>(), "--gen-steps",
      "generator training steps per stage"},
    F{"replay", "gen_warmup_steps", slot<&R::replay, &ReplaySettings::gen_warmup_steps>(),
      "--gen-warmup-steps", "extra generator steps at the first stage"},
    F{"replay", "gen_batch_size", slot<&R::replay, &ReplaySettings::gen_batch_size>(), "--gen-batch-size",
      "generator batch size"},
    // runs before the option made each step one pass over the batch
    F{"replay", "gen_shards", slot<&R::replay, &ReplaySettings::gen_shards>(), "--gen-shards",
      "generator steps cut into this many shards of the batch, each a whole pass on one thread (1: one "
      "pass, its larger products split); the results depend on it, not on --threads",
      "1"},
    F{"replay", "gen_lr", slot<&R::replay, &ReplaySettings::gen_lr>(), "--gen-lr", "generator learning rate"},
    F{"replay", "diffusion_steps", slot<&R::replay, &ReplaySettings::diffusion_steps>(), "--diffusion-steps",
      "diffusion steps T"},
    F{"replay", "sampler", choice_member<&R::replay, &ReplaySettings::sampler>(), "--sampler",
      "replay sampler"},
    F{"replay", "ddim_steps", slot<&R::replay, &ReplaySettings::ddim_steps>(), "--ddim-steps",
      "DDIM steps K (--sampler ddim)"},
    // the reference's target, which every run before the option had
    F{"replay", "prediction", choice_member<&R::replay, &ReplaySettings::prediction>(), "--prediction",
      "generator target", "\"epsilon\""},
    // runs before the option replayed raw generated windows
    F{"replay", "window_norm", choice_member<&R::replay, &ReplaySettings::window_norm>(), "--window-norm",
      "generator windows (task: standardised per task and channel; none: raw)", "\"none\""},
    // runs before the option replayed the generator's samples as they came
    F{"replay", "spread", choice_member<&R::replay, &ReplaySettings::spread>(), "--replay-spread",
      "tdgr, dgr: generated windows (anchor: each task's variety rescaled to its data's; free: as "
      "sampled)",
      "\"free\""},
    F{"replay", "source", choice_member<&R::replay, &ReplaySettings::source>(), "--replay",
      "tdgr, dgr: the replay (oracle: stored real trajectories, a diagnostic; buffer: the oracle's replay "
      "from "
      "a buffer of copies of every past stage's data, the memory a replay buffer takes)",
      "\"generator\""},
    F{"replay", "generator", choice_member<&R::replay, &ReplaySettings::generator>(), "--generator",
      "tdgr, dgr, cril: the generator (gan: WGAN-GP over single states)", "\"diffusion\""},
    F{"replay", "gan_hidden", slot<&R::replay, &ReplaySettings::gan_hidden>(), nullptr, nullptr,
      "[256, 512, 1024, 2048]"},
    F{"", "reference_run", slot<&R::reference_run>(), "--reference",
      "a --method single run directory: the s_ref of forward transfer", nullptr, C::none, true},
    F{"version", "report", &version_report_text},
    F{"version", "tdgr", &version_text},
};

// A whole number of v that fits T; throws naming where v is otherwise.
template <class T>
T whole_number(const json::Value& v) {
  const std::int64_t n = v.as_int();
  if (n < std::numeric_limits<T>::min() || n > std::numeric_limits<T>::max())
    throw std::runtime_error(v.where() + ": expected a whole number within " + std::to_string(sizeof(T) * 8) +
                             "-bit range, found " + std::to_string(n));
  return static_cast<T>(n);
}

json::Value value_of(const ConfigField& f, const RunConfig& c) {
  return std::visit(
      [&](auto m) -> json::Value {
        using M = decltype(m);
        if constexpr (std::is_same_v<M, DerivedValue>) {
          return m(c);
        } else if constexpr (std::is_same_v<M, ChoiceMember>) {
          return json::Value(m.name(c));
        } else if constexpr (std::is_same_v<M, Slot<std::string>>) {
          if (f.null_when_empty && m.get(c).empty()) return json::Value();
          return json::Value(m.get(c));
        } else {
          return json::Value(m.get(c));
        }
      },
      f.member);
}

void read_into(const ConfigField& f, const json::Value& v, RunConfig& c) {
  std::visit(
      [&](auto m) {
        using M = decltype(m);
        if constexpr (std::is_same_v<M, DerivedValue>) {
          // written for readers, recomputed from the rest
        } else if constexpr (std::is_same_v<M, Slot<int>>) {
          m.ref(c) = whole_number<int>(v);
        } else if constexpr (std::is_same_v<M, Slot<long>>) {
          m.ref(c) = whole_number<long>(v);
        } else if constexpr (std::is_same_v<M, Slot<double>>) {
          m.ref(c) = v.as_double();
        } else if constexpr (std::is_same_v<M, Slot<std::uint64_t>>) {
          m.ref(c) = v.as_uint64();
        } else if constexpr (std::is_same_v<M, ChoiceMember>) {
          const std::string& name = v.as_string();
          try {
            m.set(c, name);
          } catch (const std::runtime_error& e) {
            throw std::runtime_error(v.where() + ": " + e.what());  // config.json: key "replay.sampler": ...
          }
        } else if constexpr (std::is_same_v<M, Slot<std::string>>) {
          m.ref(c) = (f.null_when_empty && v.is_null()) ? std::string() : v.as_string();
        } else {
          std::vector<int> out;
          for (const json::Value& x : v.as_array()) out.push_back(whole_number<int>(x));
          m.ref(c) = out;
        }
      },
      f.member);
}

}  // namespace

const std::vector<ConfigField>& config_fields() { return kFields; }

const ConfigField* config_field_by_flag(const std::string& flag) {
  for (const ConfigField& f : kFields)
    if (f.flag && flag == f.flag) return &f;
  return nullptr;
}

void copy_field(const ConfigField& field, const RunConfig& from, RunConfig& to) {
  std::visit(
      [&](auto m) {
        using M = decltype(m);
        if constexpr (std::is_same_v<M, ChoiceMember>)
          m.copy(from, to);
        else if constexpr (!std::is_same_v<M, DerivedValue>)
          m.ref(to) = m.get(from);
      },
      field.member);
}

json::Value field_value(const ConfigField& field, const RunConfig& c) { return value_of(field, c); }

void set_field(const ConfigField& field, const json::Value& value, RunConfig& to) {
  if (std::holds_alternative<DerivedValue>(field.member))
    throw std::logic_error(std::string("set_field: ") + field.key + " is derived");
  read_into(field, value, to);
}

std::string config_difference(const RunConfig& a, const RunConfig& b) {
  std::string out;
  int listed = 0;
  for (const ConfigField& f : kFields) {
    // the thread count does not change results; the data's checksum is filled in when the run starts
    if (std::holds_alternative<DerivedValue>(f.member) || std::strcmp(f.key, "threads") == 0 ||
        std::strcmp(f.key, "fnv1a64") == 0)
      continue;
    const json::Value va = value_of(f, a), vb = value_of(f, b);
    if (json::dump(va, 0) == json::dump(vb, 0)) continue;
    if (++listed > 3) {
      out += ", ...";
      break;
    }
    out += (out.empty() ? "" : ", ") + std::string(*f.section ? f.section + std::string(".") : "") + f.key +
           " " + json::dump(va, 0) + " vs " + json::dump(vb, 0);
  }
  return out;
}

// Sections are written where their first row stands, so config.json's order is the table's.
json::Value to_json(const RunConfig& c) {
  json::Value v = json::Value::object();
  for (const ConfigField& f : kFields) {
    if (*f.section == '\0') {
      v.set(f.key, value_of(f, c));
      continue;
    }
    json::Value* section = v.find(f.section);
    if (!section) section = &v.set(f.section, json::Value::object()).at(f.section);
    section->set(f.key, value_of(f, c));
  }
  return v;
}

std::string field_help(const ConfigField& field) {
  std::string help = field.help ? field.help : "";
  if (field.choices) help += ": " + field.choices();
  if (const ChoiceMember* m = std::get_if<ChoiceMember>(&field.member)) help += ": " + m->names();
  return help;
}

bool is_text_field(const ConfigField& field) {
  return std::holds_alternative<Slot<std::string>>(field.member) ||
         std::holds_alternative<ChoiceMember>(field.member);
}

RunConfig config_from_json(const json::Value& v) {
  RunConfig c;
  for (const ConfigField& f : kFields) {
    if (std::holds_alternative<DerivedValue>(f.member)) continue;
    const json::Value* holder = &v;
    if (*f.section != '\0') {
      holder = v.find(f.section);
      if (!holder && section_may_be_absent(f.section)) continue;
      if (!holder) holder = &v.at(f.section);  // throws, naming the file and the section
    }
    const json::Value* value = holder->find(f.key);
    if (!value && f.absent_means) {
      read_into(f, json::parse(f.absent_means, "the default of a missing key"), c);
      continue;
    }
    read_into(f, value ? *value : holder->at(f.key), c);  // at() throws naming the missing key
  }
  c.replay.unet = current_unet_layout_name(c.replay.unet);  // a run from before the layout's rename
  validate(c);
  return c;
}

}  // namespace tdgr
