#include "trainer/train_loop.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "tdgr/rng.hpp"

namespace tdgr {

double scheduled_lr(LrSchedule schedule, double base, long step, long total) {
  if (schedule == LrSchedule::Constant || total <= 0) return base;
  const double pi = 3.14159265358979323846;
  return base * 0.5 * (1.0 + std::cos(pi * static_cast<double>(step) / static_cast<double>(total)));
}

double train_epochs(Learner& learner, const SampleSet& data, int epochs, int batch_size, std::uint64_t seed,
                    const std::function<void(const EpochReport&)>& on_epoch, LrSchedule schedule,
                    const LossTerm& extra_term, const AfterStep& after_step) {
  if (batch_size <= 0) throw std::runtime_error("batch_size: expected a positive number");
  const Eigen::Index n = data.size();
  if (n == 0) throw std::runtime_error("training data is empty");
  nn::Adam<float>& adam = learner.optimizer();
  const double base_lr = adam.lr();
  struct RestoreLr {  // also when a callback throws
    nn::Adam<float>& adam;
    double lr;
    ~RestoreLr() { adam.set_lr(lr); }
  } restore{adam, base_lr};
  const long batches_per_epoch = static_cast<long>((n + batch_size - 1) / batch_size);
  const long total_steps = batches_per_epoch * epochs;
  std::vector<Eigen::Index> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  Rng rng(derive_seed(seed, "train/shuffle"));
  nn::Matrix<float> xb, yb;
  EpochReport report;
  report.epochs = epochs;
  for (int e = 0; e < epochs; ++e) {
    for (Eigen::Index i = n - 1; i > 0; --i) {  // Fisher-Yates
      const auto j = static_cast<Eigen::Index>(rng.next_u64() % static_cast<std::uint64_t>(i + 1));
      std::swap(order[i], order[j]);
    }
    double loss_sum = 0;
    long batches = 0;
    for (Eigen::Index start = 0; start < n; start += batch_size) {
      const Eigen::Index b = std::min<Eigen::Index>(batch_size, n - start);
      nn::ensure_shape(xb, b, data.inputs.cols());
      nn::ensure_shape(yb, b, data.targets.cols());
      for (Eigen::Index r = 0; r < b; ++r) {
        xb.row(r) = data.inputs.row(order[start + r]);
        yb.row(r) = data.targets.row(order[start + r]);
      }
      adam.set_lr(scheduled_lr(schedule, base_lr, report.steps + batches, total_steps));
      if (extra_term) {
        loss_sum += learner.compute_gradients(xb, yb);
        loss_sum += extra_term(learner);
        adam.step();
      } else {
        loss_sum += learner.train_step(xb, yb);  // Adam fused into the backward
      }
      if (after_step) after_step(learner);
      // A loss that is no longer a number stops the run here, with one line, instead of training on for
      // every stage and ending "complete" (issue 22, case 3).
      if (!std::isfinite(loss_sum))
        throw std::runtime_error("learner: the training loss is not finite at epoch " +
                                 std::to_string(e + 1) + " of " + std::to_string(epochs) + ", step " +
                                 std::to_string(batches + 1) +
                                 " (diverged: check the data's ranges and the learning rate)");
      ++batches;
    }
    report.epoch = e + 1;
    report.mean_loss = loss_sum / batches;
    report.steps += batches;
    if (on_epoch) on_epoch(report);
  }
  return report.mean_loss;
}

}  // namespace tdgr
