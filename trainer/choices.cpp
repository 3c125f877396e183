#include "trainer/choices.hpp"

namespace tdgr {

template <>
const ChoiceSet<Benchmark>& choice_set() {
  static const ChoiceSet<Benchmark> s{
      "--benchmark",
      "benchmark",
      {{Benchmark::CW10, "cw10", "the ten Continual World tasks, one stage each"},
       {Benchmark::CW20, "cw20", "CW10 twice"},
       {Benchmark::BB10, "bb10", "blurry boundaries: ten buckets mixing neighbouring tasks"}}};
  return s;
}

template <>
const ChoiceSet<Sampler>& choice_set() {
  static const ChoiceSet<Sampler> s{"--sampler",
                                    "sampler",
                                    {{Sampler::DDPM, "ddpm", "every diffusion step"},
                                     {Sampler::DDIM, "ddim", "--ddim-steps deterministic DDIM steps"}}};
  return s;
}

template <>
const ChoiceSet<Prediction>& choice_set() {
  static const ChoiceSet<Prediction> s{"--prediction",
                                       "target",
                                       {{Prediction::Epsilon, "epsilon", "the noise (the reference)"},
                                        {Prediction::X0, "x0", "the clean window"},
                                        {Prediction::V, "v", "v = a eps - s x0"}}};
  return s;
}

template <>
const ChoiceSet<WindowNorm>& choice_set() {
  static const ChoiceSet<WindowNorm> s{
      "--window-norm",
      "normalisation",
      {{WindowNorm::Task, "task", "windows standardised per task and channel"},
       {WindowNorm::None, "none", "raw windows"}}};
  return s;
}

template <>
const ChoiceSet<ReplaySpread>& choice_set() {
  static const ChoiceSet<ReplaySpread> s{
      "--replay-spread",
      "replay spread",
      {{ReplaySpread::Anchor, "anchor", "each replayed task's variety set back to its data's"},
       {ReplaySpread::Free, "free", "the generator's samples as they come"}}};
  return s;
}

template <>
const ChoiceSet<LrSchedule>& choice_set() {
  static const ChoiceSet<LrSchedule> s{
      "--lr-schedule",
      "schedule",
      {{LrSchedule::Constant, "constant", "the same lr throughout (the reference)"},
       {LrSchedule::Cosine, "cosine", "a half cosine to 0 over each stage"}}};
  return s;
}

template <>
const ChoiceSet<ReplaySource>& choice_set() {
  static const ChoiceSet<ReplaySource> s{
      "--replay",
      "replay source",
      {{ReplaySource::Generator, "generator", "generated replay"},
       {ReplaySource::Oracle, "oracle", "stored real trajectories through the same budget (a diagnostic)"},
       {ReplaySource::Buffer, "buffer", "the oracle's replay from a buffer of copies of past stages' data"}}};
  return s;
}

template <>
const ChoiceSet<GeneratorFamily>& choice_set() {
  static const ChoiceSet<GeneratorFamily> s{"--generator",
                                            "generator",
                                            {{GeneratorFamily::Diffusion, "diffusion", "the temporal U-net"},
                                             {GeneratorFamily::Gan, "gan", "WGAN-GP over single states"}}};
  return s;
}

template <>
const ChoiceSet<PacknetEval>& choice_set() {
  static const ChoiceSet<PacknetEval> s{
      "--packnet-eval",
      "choice",
      {{PacknetEval::Task, "task", "each task with its stages' weights"},
       {PacknetEval::Whole, "whole", "every task with the whole network (the reference's quirk)"}}};
  return s;
}

template <>
const ChoiceSet<ResetObs>& choice_set() {
  static const ChoiceSet<ResetObs> s{
      "--reset-obs",
      "reset observation",
      {{ResetObs::fresh, "fresh", "the first observation's previous frame is its current frame"},
       {ResetObs::metaworld, "metaworld", "it is the previous episode's last frame, as Meta-World's"}}};
  return s;
}

}  // namespace tdgr
