#include "runtime/task_registry.hpp"

#include "runtime/tasks/tasks.hpp"

namespace tdgr {

namespace {
constexpr Vec3 kLow{-0.5, 0.40, 0.05};
constexpr Vec3 kHigh{0.5, 1.0, 0.5};
constexpr Vec3 kNear{0, 0.4, 0.2};  // hand_init of hammer, faucet-close, window-close
constexpr Vec3 kMid{0, 0.6, 0.2};   // hand_init of the others

// cw10-tasks.md §3: hand init, mocap bounds (two tasks widen them) and the expert's gain.
const TaskEntry kTasks[kNumTasks] = {
    {{"hammer", 0, "hammer.xml", kNear, kLow, kHigh, 10}, create_hammer, hammer_expert},
    {{"push-wall", 1, "push_wall.xml", kMid, kLow, kHigh, 10}, create_push_wall, push_wall_expert},
    {{"faucet-close", 2, "faucet_close.xml", kNear, {-0.5, 0.40, -0.15}, kHigh, 25},
     create_faucet_close,
     faucet_close_expert},
    {{"push-back", 3, "push_back.xml", kMid, kLow, kHigh, 10}, create_push_back, push_back_expert},
    {{"stick-pull", 4, "stick_pull.xml", kMid, {-0.5, 0.35, 0.05}, kHigh, 25},
     create_stick_pull,
     stick_pull_expert},
    {{"handle-press-side", 5, "handle_press_side.xml", kMid, kLow, kHigh, 25},
     create_handle_press_side,
     handle_press_side_expert},
    {{"push", 6, "push.xml", kMid, kLow, kHigh, 10}, create_push, push_expert},
    {{"shelf-place", 7, "shelf_place.xml", kMid, kLow, kHigh, 25}, create_shelf_place, shelf_place_expert},
    {{"window-close", 8, "window_close.xml", kNear, kLow, kHigh, 25},
     create_window_close,
     window_close_expert},
    {{"peg-unplug-side", 9, "peg_unplug_side.xml", kMid, kLow, kHigh, 25},
     create_peg_unplug_side,
     peg_unplug_side_expert},
};
}  // namespace

int task_count() { return kNumTasks; }
const TaskEntry& task_entry(int index) { return kTasks[index]; }

const TaskEntry* find_task(std::string_view name) {
  constexpr std::string_view suffix = "-v2";
  if (name.size() > suffix.size() && name.substr(name.size() - suffix.size()) == suffix)
    name.remove_suffix(suffix.size());
  for (const TaskEntry& t : kTasks)
    if (name == t.info.name) return &t;
  return nullptr;
}

std::string task_names() {
  std::string names;
  for (const TaskEntry& t : kTasks) {
    if (!names.empty()) names += ", ";
    names += t.info.name;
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
