#include "tdgr/task_registry.hpp"

namespace tdgr {

// Every task, by the id its file gives TDGR_DEFINE_TASK, in CW10 order (a row's index is its place
// here; tests/runtime/test_registry.cpp checks it).
// clang-format off
#define TDGR_TASKS(X) \
  X(hammer) X(push_wall) X(faucet_close) X(push_back) X(stick_pull) X(handle_press_side) X(push) \
  X(shelf_place) X(window_close) X(peg_unplug_side)
// clang-format on

#define TDGR_DECLARE_TASK(id) extern const TaskEntry id##_task;
TDGR_TASKS(TDGR_DECLARE_TASK)
#undef TDGR_DECLARE_TASK

namespace {
#define TDGR_TASK_ROW(id) &id##_task,
const TaskEntry* const kTasks[] = {TDGR_TASKS(TDGR_TASK_ROW)};
#undef TDGR_TASK_ROW
static_assert(sizeof kTasks / sizeof kTasks[0] == kNumTasks, "CW10 has ten tasks");
}  // namespace

int task_count() { return kNumTasks; }
const TaskEntry& task_entry(int index) { return *kTasks[index]; }

const TaskEntry* find_task(std::string_view name) {
  constexpr std::string_view suffix = "-v2";
  if (name.size() > suffix.size() && name.substr(name.size() - suffix.size()) == suffix)
    name.remove_suffix(suffix.size());
  for (const TaskEntry* t : kTasks)
    if (name == t->info.name) return t;
  return nullptr;
}

std::string task_names() {
  std::string names;
  for (const TaskEntry* t : kTasks) {
    if (!names.empty()) names += ", ";
    names += t->info.name;
  }
  return names;
}

std::unique_ptr<Task> create_task(std::string_view name, Status* status) {
  const TaskEntry* entry = find_task(name);
  if (!entry) {
    *status = Status::error(StatusCode::not_found, "unknown task '%.*s'; valid tasks: %s",
                            static_cast<int>(name.size()), name.data(), task_names().c_str());
    return nullptr;
  }
  return entry->create(entry->info, status);
}

}  // namespace tdgr
