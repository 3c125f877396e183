#pragma once
// The one table of a run's configuration: for every field of RunConfig, where it lives in config.json,
// the flag that sets it and its help text, and what a config.json written before the field existed
// meant. The command line (cli/tdgr.cpp registers each flag from its row), the overrides of a preset
// (resolve_run_config), to_json and config_from_json all walk this table, so a new setting is one struct
// member, one row, and (when it has a range) one line of validate().
//
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "trainer/json.hpp"
#include "trainer/run_config.hpp"

namespace tdgr {

// A value written but never read back: derived from the rest of the config (the generator family, the
// version that wrote the file).
using DerivedValue = json::Value (*)(const RunConfig&);

// Where a field lives in RunConfig: its member (slot<&RunConfig::seed>()) or a member of one of its
// sections (slot<&RunConfig::learner, &LearnerSettings::lr>()), read and written through these.
template <class T>
struct Slot {
  const T& (*get)(const RunConfig&);
  T& (*ref)(RunConfig&);
};

// A setting that is one value of an enum of trainer/choices.hpp, read and written as its name:
// choice_member<&RunConfig::replay, &ReplaySettings::sampler>().
struct ChoiceMember {
  const char* (*name)(const RunConfig&);
  void (*set)(RunConfig&, const std::string& name);  // throws the choice's "unknown" line
  void (*copy)(const RunConfig& from, RunConfig& to);
  std::string (*names)();  // "a, b, c"
};

template <auto First, auto Second = nullptr>
ChoiceMember choice_member();

using ConfigMember = std::variant<Slot<int>, Slot<long>, Slot<double>, Slot<std::uint64_t>, Slot<std::string>,
                                  Slot<std::vector<int>>, ChoiceMember, DerivedValue>;

// How the command line checks a flag's text before it is converted (a seed "-1" must not wrap).
enum class FlagCheck { none, unsigned_integer, thread_count };

struct ConfigField {
  const char* section;  // "" (top level), or the object it sits in: "data", "learner", "eval", ...
  const char* key;
  ConfigMember member;
  const char* flag = nullptr;  // nullptr: not set on the command line
  const char* help = nullptr;
  // What a config.json without this key meant, as JSON text; nullptr: the key is required. A section
  // that may be missing altogether (config_fields.cpp says which) leaves RunConfig's defaults instead.
  const char* absent_means = nullptr;
  FlagCheck check = FlagCheck::none;
  bool null_when_empty = false;  // an empty string is written as null (and null read as empty)
  // The valid values' owner ("finetune, multitask, ..."), appended to the help; nullptr: none to list
  // (or, for a ChoiceMember, its enum's names).
  std::string (*choices)() = nullptr;
};

// Whether the field is written as text in config.json (a string or a choice's name).
bool is_text_field(const ConfigField& field);

// The flag's help text: its help, then the valid values where a registry owns them.
std::string field_help(const ConfigField& field);

// In config.json's order.
const std::vector<ConfigField>& config_fields();
// The row of a flag ("--epochs"); nullptr if no field has it.
const ConfigField* config_field_by_flag(const std::string& flag);
// Copies one field's value from `from` to `to` (a flag's value over a preset's).
void copy_field(const ConfigField& field, const RunConfig& from, RunConfig& to);
// One field's value as config.json writes it.
json::Value field_value(const ConfigField& field, const RunConfig& c);
// Sets one field from a JSON value (a number or a string, as config.json holds it); throws naming
// `where` and what was expected.
void set_field(const ConfigField& field, const json::Value& value, RunConfig& to);
// "" when a and b are the same run; otherwise the first fields that differ, as "seed 1 vs 2". Neither the
// thread count (results do not depend on it) nor the data's checksum (found when a run starts) count.
std::string config_difference(const RunConfig& a, const RunConfig& b);

}  // namespace tdgr
