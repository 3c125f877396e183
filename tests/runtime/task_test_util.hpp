#pragma once
// Helpers for the per-task tests: build a task by name, step an expert, poke the simulator state.
#include <doctest/doctest.h>

#include <memory>

#include "tdgr/control_loop.hpp"
#include "tdgr/task_registry.hpp"

namespace tdgr::test {

inline std::unique_ptr<Task> make(const char* name) {
  Status s;
  auto task = create_task(name, &s);
  REQUIRE_MESSAGE(task, s.what());
  return task;
}

// The value of an observation slot as the task reports it right now.
inline Vec3 obs3(const Task& t, int index) {
  const double* o = t.observation();
  return {o[index], o[index + 1], o[index + 2]};
}

// After writing qpos directly, recompute kinematics so success() sees the new state.
inline void forward(Task& t) { mj_forward(t.model(), t.data()); }

inline int joint_qpos(const Task& t, const char* joint) {
  const int id = mj_name2id(t.model(), mjOBJ_JOINT, joint);
  REQUIRE_MESSAGE(id >= 0, joint);
  return t.model()->jnt_qposadr[id];
}

inline int body_id(const Task& t, const char* body) {
  const int id = mj_name2id(t.model(), mjOBJ_BODY, body);
  REQUIRE_MESSAGE(id >= 0, body);
  return id;
}

inline int site_id(const Task& t, const char* site) {
  const int id = mj_name2id(t.model(), mjOBJ_SITE, site);
  REQUIRE_MESSAGE(id >= 0, site);
  return id;
}

}  // namespace tdgr::test
