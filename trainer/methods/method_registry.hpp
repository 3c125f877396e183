#pragma once
// The methods tdgr can train, each described once: its name on the command line, its label in tables,
// the generator it trains and what that generator is, and how to make it. A method's file defines its
// row with TDGR_DEFINE_METHOD; method_registry.cpp lists the rows in one line, and every other part of
// the trainer (validation, the protocol, export, report, ablate) asks the registry instead of comparing
// names.
#include <memory>
#include <string>
#include <vector>

#include "trainer/run_config.hpp"

namespace tdgr {

class Method;

struct MethodInfo {
  const char* name;   // --method
  const char* label;  // in tables ("t-DGR")
  // The generator family it trains ("diffusion"), or nullptr for methods without a generator.
  const char* generator;
  // Its generator is a window generator (replay/window_generator.hpp): measured by replay fidelity,
  // exported as generator.tdgrg, and --replay oracle may stand in for it.
  bool window_replay;
  bool time_conditioned;  // the window generator is conditioned on trajectory time (t-DGR)
  // Judges each stage's own task with a fresh learner: the single-task reference of forward transfer.
  bool single_task;
  std::unique_ptr<Method> (*make)(const RunConfig& cfg);
  // The config.json section of settings only this method reads ("ewc"), or nullptr: `tdgr report`
  // leaves such a section out of every other method's settings.
  const char* settings_section = nullptr;
  // Its policy acts for each task with owner masks (Method::policy_masks, PackNet): exported with them.
  bool masked_policy = false;
};

// Whether some method owns config.json section `section` (MethodInfo::settings_section).
bool is_method_section(const std::string& section);

// In the order of `tdgr train --help`.
const std::vector<const MethodInfo*>& method_registry();
// The row of a method name; throws "--method: unknown method 'x'; valid: ..." for any other.
const MethodInfo& method_info(const std::string& name);
// The row, or nullptr.
const MethodInfo* find_method_info(const std::string& name);
// "finetune, multitask, ..." for messages.
std::string method_name_list();

}  // namespace tdgr

// Defines the registry row of method `id` (listed by the same id in method_registry.cpp):
//   TDGR_DEFINE_METHOD(dgr){"dgr", "DGR", "diffusion", true, false, false, &make_dgr};
#define TDGR_DEFINE_METHOD(id)                 \
  extern const ::tdgr::MethodInfo id##_method; \
  const ::tdgr::MethodInfo id##_method
