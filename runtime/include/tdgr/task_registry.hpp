#pragma once
// The CW10 tasks by name, in Continual World's order (which is also the one-hot order).
#include <memory>
#include <string>
#include <string_view>

#include "tdgr/expert.hpp"
#include "tdgr/task.hpp"

namespace tdgr {

struct TaskEntry {
  TaskInfo info;
  std::unique_ptr<Task> (*create)(const TaskInfo& info, Status* status);
  ExpertFn expert;
};

int task_count();
const TaskEntry& task_entry(int index);
// Accepts "push" and "push-v2"; nullptr for an unknown name.
const TaskEntry* find_task(std::string_view name);
// "hammer, push-wall, ..." for error messages.
std::string task_names();
// Loads and binds the named task. An unknown name gives a status listing the valid ones.
std::unique_ptr<Task> create_task(std::string_view name, Status* status);

}  // namespace tdgr
