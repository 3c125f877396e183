#pragma once
// Picks, step by step, the faster of two ways of running a step that give the same result (the
// generator's step on its thread team or on the calling thread alone): each way's recent wall time is
// kept, the faster is used, and one step in kExplore runs the other way, so that a change of load, or of
// the threads a team has, is noticed. Only speed depends on the choice, never a result.
namespace tdgr {

class FasterOfTwo {
 public:
  static constexpr long kExplore = 16;
  static constexpr int kWarmup = 4;  // steps each way before choosing

  // Whether step `step` should take the second way.
  bool second(long step) const {
    if (count_[1] < kWarmup) return true;
    if (count_[0] < kWarmup) return false;
    const bool faster = mean_[1] < mean_[0];
    return step % kExplore == 0 ? !faster : faster;
  }
  void record(bool second_way, double seconds) {
    const int i = second_way ? 1 : 0;
    mean_[i] = count_[i] == 0 ? seconds : 0.8 * mean_[i] + 0.2 * seconds;
    ++count_[i];
  }
  // Forgets the second way's times (its conditions changed: e.g. the team gained a thread).
  void reset_second() { count_[1] = 0; }

 private:
  double mean_[2] = {0, 0};
  long count_[2] = {0, 0};
};

}  // namespace tdgr
