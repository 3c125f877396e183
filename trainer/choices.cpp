#include "trainer/choices.hpp"

#include <stdexcept>

namespace tdgr {

const ChoiceSet& benchmark_choices() {
  static const ChoiceSet s{"--benchmark",
                           "benchmark",
                           {{"cw10", "the ten Continual World tasks, one stage each"},
                            {"cw20", "CW10 twice"},
                            {"bb10", "blurry boundaries: ten buckets mixing neighbouring tasks"}}};
  return s;
}

const ChoiceSet& sampler_choices() {
  static const ChoiceSet s{
      "--sampler",
      "sampler",
      {{"ddpm", "every diffusion step"}, {"ddim", "--ddim-steps deterministic DDIM steps"}}};
  return s;
}

const ChoiceSet& prediction_choices() {
  static const ChoiceSet s{
      "--prediction",
      "target",
      {{"epsilon", "the noise (the reference)"}, {"x0", "the clean window"}, {"v", "v = a eps - s x0"}}};
  return s;
}

const ChoiceSet& window_norm_choices() {
  static const ChoiceSet s{"--window-norm",
                           "normalisation",
                           {{"task", "windows standardised per task and channel"}, {"none", "raw windows"}}};
  return s;
}

const ChoiceSet& lr_schedule_choices() {
  static const ChoiceSet s{"--lr-schedule",
                           "schedule",
                           {{"constant", "the same lr throughout (the reference)"},
                            {"cosine", "a half cosine to 0 over each stage"}}};
  return s;
}

const ChoiceSet& replay_source_choices() {
  static const ChoiceSet s{"--replay",
                           "replay source",
                           {{"generator", "generated replay"},
                            {"oracle", "stored real trajectories through the same budget (a diagnostic)"},
                            {"buffer", "the oracle's replay from a buffer of copies of past stages' data"}}};
  return s;
}

const ChoiceSet& generator_choices() {
  static const ChoiceSet s{"--generator",
                           "generator",
                           {{"diffusion", "the temporal U-net"}, {"gan", "WGAN-GP over single states"}}};
  return s;
}

const ChoiceSet& packnet_eval_choices() {
  static const ChoiceSet s{"--packnet-eval",
                           "choice",
                           {{"task", "each task with its stages' weights"},
                            {"whole", "every task with the whole network (the reference's quirk)"}}};
  return s;
}

bool is_choice(const ChoiceSet& set, const std::string& value) {
  for (const Choice& c : set.choices)
    if (value == c.name) return true;
  return false;
}

void require_choice(const ChoiceSet& set, const std::string& value) {
  if (!is_choice(set, value))
    throw std::runtime_error(std::string(set.flag) + ": unknown " + set.what + " '" + value +
                             "'; valid: " + choice_names(set));
}

std::string choice_names(const ChoiceSet& set) {
  std::string out;
  for (const Choice& c : set.choices) out += (out.empty() ? "" : ", ") + std::string(c.name);
  return out;
}

}  // namespace tdgr
