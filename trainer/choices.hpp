#pragma once
// The named settings of a run that take one value of a fixed set (benchmark, sampler, prediction target,
// window normalisation, lr schedule, replay source, generator family, PackNet's evaluation): each is an
// enum, and its one table here gives every value's name (as the flag and config.json write it) and
// meaning. Text becomes an enum at the edges only (the flag, config.json, a sweep file: parse_choice),
// so the code that acts on a setting compares enums, and a misspelt name cannot compile.
// Methods, tasks and U-net layouts are registries of their own, with a row per entry
// (methods/method_registry, runtime/task_registry, replay/window_generator's unet_layouts()).
#include <stdexcept>
#include <string>
#include <vector>

#include "tdgr/reset_obs.hpp"

namespace tdgr {

enum class Benchmark { CW10, CW20, BB10 };
enum class Sampler { DDPM, DDIM };
// What the diffusion net predicts (diffusion/gaussian_diffusion.hpp says why there are three).
enum class Prediction { Epsilon, X0, V };
enum class WindowNorm { Task, None };
// What replay does to the variety of generated windows (replay/spread_anchor.hpp).
enum class ReplaySpread { Anchor, Free };
// The learner's lr over a stage (train_loop.hpp).
enum class LrSchedule { Constant, Cosine };
enum class ReplaySource { Generator, Oracle, Buffer };
enum class GeneratorFamily { Diffusion, Gan };
enum class PacknetEval { Task, Whole };

template <class E>
struct Choice {
  E value;
  const char* name;
  const char* meaning;
};

template <class E>
struct ChoiceSet {
  const char* flag;  // "--sampler"
  const char* what;  // "sampler", as in "unknown sampler 'x'"
  std::vector<Choice<E>> choices;
};

// The table of an enum; one specialisation per enum above, in choices.cpp.
template <class E>
const ChoiceSet<E>& choice_set();
template <>
const ChoiceSet<Benchmark>& choice_set();
template <>
const ChoiceSet<Sampler>& choice_set();
template <>
const ChoiceSet<Prediction>& choice_set();
template <>
const ChoiceSet<WindowNorm>& choice_set();
template <>
const ChoiceSet<ReplaySpread>& choice_set();
template <>
const ChoiceSet<LrSchedule>& choice_set();
template <>
const ChoiceSet<ReplaySource>& choice_set();
template <>
const ChoiceSet<GeneratorFamily>& choice_set();
template <>
const ChoiceSet<PacknetEval>& choice_set();
template <>
const ChoiceSet<ResetObs>& choice_set();  // the runtime's enum (tdgr/reset_obs.hpp)

// "a, b, c"
template <class E>
std::string choice_names() {
  std::string out;
  for (const Choice<E>& c : choice_set<E>().choices) out += (out.empty() ? "" : ", ") + std::string(c.name);
  return out;
}

// The name config.json and the flag write.
template <class E>
const char* choice_name(E value) {
  for (const Choice<E>& c : choice_set<E>().choices)
    if (c.value == value) return c.name;
  throw std::logic_error(std::string(choice_set<E>().what) + ": a value without a name");
}

// Throws std::runtime_error("FLAG: unknown WHAT 'NAME'; valid: a, b") for a name not in the set.
template <class E>
E parse_choice(const std::string& name) {
  const ChoiceSet<E>& set = choice_set<E>();
  for (const Choice<E>& c : set.choices)
    if (name == c.name) return c.value;
  throw std::runtime_error(std::string(set.flag) + ": unknown " + set.what + " '" + name +
                           "'; valid: " + choice_names<E>());
}

}  // namespace tdgr
