#pragma once
// Picks, job by job, the faster of two ways of running a job that give the same result (the
// generator's step on its thread team or on the calling thread alone; the learner's step on all its
// threads or on the caller's alone): each way's recent cost is kept, the faster is used, and one job in
// kExplore runs the other way, so that a change of load, or of the threads a team has, is noticed.
// Only speed depends on the choice, never a result.
namespace tdgr {

class FasterOfTwo {
 public:
  static constexpr long kExplore = 16;
  static constexpr int kWarmup = 4;  // jobs each way before choosing

  // Whether the next job should take the second way.
  bool choose_second() {
    const long job = jobs_++;
    if (count_[1] < kWarmup) return true;
    if (count_[0] < kWarmup) return false;
    const bool faster = cost_[1] < cost_[0];
    return job % kExplore == 0 ? !faster : faster;
  }
  // A job's cost (seconds, or seconds per unit of work where jobs differ in size). One slow job (the
  // thread preempted) moves the mean only so far.
  void record(bool second_way, double cost) {
    const int i = second_way ? 1 : 0;
    double& c = cost_[i];
    c = count_[i] == 0 ? cost : 0.8 * c + 0.2 * (cost < 4 * c ? cost : 4 * c);
    ++count_[i];
  }
  // Forgets the second way's costs (its conditions changed: e.g. the team gained a thread).
  void reset_second() { count_[1] = 0; }

 private:
  double cost_[2] = {0, 0};
  long count_[2] = {0, 0};
  long jobs_ = 0;
};

}  // namespace tdgr
