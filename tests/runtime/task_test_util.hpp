#pragma once
// Helpers for the per-task tests: build a task by name, poke the simulator state, and the checks they
// share (reset ranges, observation slots, the success test's edge).
#include <doctest/doctest.h>

#include <cmath>
#include <initializer_list>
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

// lo <= v <= hi: a reset range holds.
inline void check_between(double v, double lo, double hi) {
  INFO(v, " in [", lo, ", ", hi, "]");
  CHECK(v >= lo);
  CHECK(v <= hi);
}

// The values from p on equal `want`, each within doctest's default Approx or exactly when exact.
inline void check_values(const double* p, std::initializer_list<double> want, bool exact = false) {
  int i = 0;
  for (double w : want) {
    INFO("value ", i);
    if (exact)
      CHECK(p[i] == w);
    else
      CHECK(p[i] == doctest::Approx(w));
    ++i;
  }
}

// Observation slots [from, to) hold zeros: an absent quaternion or second object.
inline void check_zero_slots(const double* o, int from, int to) {
  for (int i = from; i < to; ++i) CHECK(o[i] == 0.0);
}

// Observation slots 7-10 hold scipy's (x, y, z, w) identity quaternion: an upright object.
inline void check_upright_xyzw(const double* o) {
  for (int i = 0; i < 4; ++i) CHECK(o[7 + i] == doctest::Approx(i == 3 ? 1 : 0).epsilon(1e-6));
}

// Right after a reset the previous-frame half repeats the current frame (the project's fresh start).
inline void check_fresh_previous_frame(const double* o) {
  for (int i = 0; i < 18; ++i) CHECK(o[18 + i] == o[i]);
}

// Resets `task` with seeds 0 .. seeds - 1 and hands each fresh observation to check(o). Every one must
// also repeat its frame in the previous-frame half (the project's fresh start, ResetObs::fresh).
template <class Check>
void for_each_reset(Task& task, int seeds, Check check) {
  for (int seed = 0; seed < seeds; ++seed) {
    CAPTURE(seed);
    task.reset(static_cast<std::uint64_t>(seed));
    const double* o = task.observation();
    check(o);
    check_fresh_previous_frame(o);
  }
}

// The success test's edge: with put(outside) the task has not succeeded, with put(inside) it has.
// put writes qpos; kinematics are recomputed after it.
template <class Put>
void check_success_edge(Task& t, Put put, double outside, double inside) {
  put(outside);
  forward(t);
  CHECK_FALSE(t.success());
  put(inside);
  forward(t);
  CHECK(t.success());
}

// The same for a free body placed at the goal but for an offset along one axis.
inline void check_free_body_success_edge(Task& t, const char* joint, int axis, double outside,
                                         double inside) {
  const int q = joint_qpos(t, joint);
  const Vec3 g = t.goal();
  check_success_edge(
      t,
      [&](double offset) {
        for (int k = 0; k < 3; ++k) t.data()->qpos[q + k] = g[k] + (k == axis ? offset : 0.0);
      },
      outside, inside);
}

// The same for one hinge or slide joint set to a position.
inline void check_joint_success_edge(Task& t, const char* joint, double outside, double inside) {
  const int q = joint_qpos(t, joint);
  check_success_edge(
      t, [&](double v) { t.data()->qpos[q] = v; }, outside, inside);
}

// A pushed block's object slots: turn it by `angle` about z and step once; obj1 is then its geom
// position and its quaternion scipy's (x, y, z, w).
inline void check_geom_position_and_xyzw_quaternion(const char* name, double angle) {
  auto task = make(name);
  task->reset(5);
  const int q = joint_qpos(*task, "objjoint");
  mjData* d = task->data();
  d->qpos[q + 3] = std::cos(angle / 2);
  d->qpos[q + 4] = d->qpos[q + 5] = 0;
  d->qpos[q + 6] = std::sin(angle / 2);
  const double a[4] = {0, 0, 0, 0};
  task->step(a);
  const double* o = task->observation();
  const double want[4] = {0, 0, std::sin(angle / 2), std::cos(angle / 2)};
  for (int i = 0; i < 4; ++i) CHECK(o[7 + i] == doctest::Approx(want[i]).epsilon(1e-3));
  const int g = mj_name2id(task->model(), mjOBJ_GEOM, "objGeom");
  for (int i = 0; i < 3; ++i) CHECK(o[4 + i] == d->geom_xpos[3 * g + i]);
}

}  // namespace tdgr::test
