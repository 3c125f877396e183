#pragma once
// Building blocks shared by the ten scripted experts (cw10-tasks.md §2): read the observation, pick a
// target for the hand, act a[0:3] = p (target - hand) with no clipping, and a constant grip effort.
// Experts are stateless functions of the observation.
#include <cmath>

#include "tdgr/task.hpp"

namespace tdgr {

using ExpertFn = void (*)(const double obs[kObsDim], double action[kActionDim]);

struct ExpertView {
  Vec3 hand, obj1, obj2, goal;
  double gripper;
  explicit ExpertView(const double* o)
      : hand{o[0], o[1], o[2]},
        obj1{o[4], o[5], o[6]},
        obj2{o[11], o[12], o[13]},
        goal{o[36], o[37], o[38]},
        gripper(o[3]) {}
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

inline double xy_dist(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }
inline double z_dist(const Vec3& a, const Vec3& b) { return std::fabs(a[2] - b[2]); }
inline double dist3(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

inline void move_to(const Vec3& hand, const Vec3& target, double p, double grab, double action[kActionDim]) {
  for (int i = 0; i < 3; ++i) action[i] = p * (target[i] - hand[i]);
  action[3] = grab;
}

}  // namespace tdgr
