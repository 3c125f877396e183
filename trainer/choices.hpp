#pragma once
// The one list of valid values of every run setting that is a name from a fixed set (benchmarks,
// samplers, prediction targets, window normalisations, lr schedules, replay sources, generator families,
// PackNet's evaluation), with what each means. validate() checks against it, the flags' help lists it
// (config_fields.cpp), and the code that acts on a value compares with these names. Methods, tasks and
// U-net layouts have registries of their own (methods/method_registry, runtime/task_registry,
// replay/window_generator's unet_layouts()).
#include <string>
#include <vector>

namespace tdgr {

struct Choice {
  const char* name;
  const char* meaning;
};

struct ChoiceSet {
  const char* flag;  // "--sampler"
  const char* what;  // "sampler", as in "unknown sampler 'x'"
  std::vector<Choice> choices;
};

const ChoiceSet& benchmark_choices();
const ChoiceSet& sampler_choices();
const ChoiceSet& prediction_choices();
const ChoiceSet& window_norm_choices();
const ChoiceSet& lr_schedule_choices();
const ChoiceSet& replay_source_choices();
const ChoiceSet& generator_choices();
const ChoiceSet& packnet_eval_choices();

bool is_choice(const ChoiceSet& set, const std::string& value);
// Throws std::runtime_error("FLAG: unknown WHAT 'VALUE'; valid: a, b") for a value not in the set.
void require_choice(const ChoiceSet& set, const std::string& value);
// "a, b, c"
std::string choice_names(const ChoiceSet& set);

}  // namespace tdgr
