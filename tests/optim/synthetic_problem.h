// A synthetic generic problem for the optimizer tests: cost = |z - c|^2 over the box
// [0.5, 5] x [0.5, 5] x [0.52, 0.98], optionally subject to g(z) = z0 + z1 - 3 <= 0,
// with residuals sqrt(2) (z - c); it records every point it is asked for. And a kinked
// variant with smooth stand-ins for the local stage, one with two bowls, and a wrapper
// that makes any of them slow.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "tstune/optim/problem.h"
#include "tstune/optim/tuner.h"

namespace tstune::test {

class QuadraticProblem final : public Problem {
 public:
  QuadraticProblem(const Eigen::Vector3d& target, bool constrained) : target_(target), constrained_(constrained) {}

  Eigen::VectorXd LowerBounds() const override { return Eigen::Vector3d(0.5, 0.5, 0.52); }
  Eigen::VectorXd UpperBounds() const override { return Eigen::Vector3d(5.0, 5.0, 0.98); }
  // An infeasible start (g = 2 with the constraint).
  Eigen::VectorXd StartPoint() const override { return Eigen::Vector3d(1.0, 4.0, 0.7); }
  int num_constraints() const override { return constrained_ ? 1 : 0; }
  int num_residuals() const override { return 3; }
  std::vector<Evaluation> EvaluateBatch(const std::vector<Eigen::VectorXd>& points, int /*threads*/) const override {
    std::vector<Evaluation> out;
    for (const Eigen::VectorXd& z : points) out.push_back(At(z));
    std::lock_guard<std::mutex> lock(mutex_);
    evaluated_.insert(evaluated_.end(), points.begin(), points.end());
    batch_sizes_.push_back(static_cast<int>(points.size()));
    return out;
  }
  Evaluation At(const Eigen::VectorXd& z) const {
    Evaluation e;
    for (int i = 0; i < 3; ++i) {
      e.residuals.push_back(std::sqrt(2.0) * (z[i] - target_[i]));
      e.cost += (z[i] - target_[i]) * (z[i] - target_[i]);
    }
    if (constrained_) e.constraints = {z[0] + z[1] - 3.0};
    return e;
  }

  const Eigen::Vector3d& target() const { return target_; }
  std::vector<Eigen::VectorXd> evaluated() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return evaluated_;
  }
  // The size of every EvaluateBatch call, in order.
  std::vector<int> batch_sizes() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return batch_sizes_;
  }

 private:
  Eigen::Vector3d target_;
  bool constrained_;
  mutable std::mutex mutex_;
  mutable std::vector<Eigen::VectorXd> evaluated_;
  mutable std::vector<int> batch_sizes_;
};

// cost = sum_i |z_i - c_i| on QuadraticProblem's box and constraint: a kink at the
// optimum, where the residuals sqrt(2 |z_i - c_i|) have infinite slope. Its smooth
// stand-ins: the signed residuals sign(x) sqrt(2 (sqrt(x^2 + d^2) - d)), x = z_i - c_i,
// d = 0.01 (half their squares are the pseudo-Huber cost), and the constraint shifted by
// +0.05, a bias like a soft peak's, which the local stage's anchoring must remove.
class KinkedProblem final : public Problem {
 public:
  KinkedProblem(const Eigen::Vector3d& target, bool constrained) : shape_(target, constrained) {}

  Eigen::VectorXd LowerBounds() const override { return shape_.LowerBounds(); }
  Eigen::VectorXd UpperBounds() const override { return shape_.UpperBounds(); }
  Eigen::VectorXd StartPoint() const override { return shape_.StartPoint(); }
  int num_constraints() const override { return shape_.num_constraints(); }
  int num_residuals() const override { return 3; }
  bool has_smooth_residuals() const override { return true; }
  std::vector<Evaluation> EvaluateBatch(const std::vector<Eigen::VectorXd>& points, int /*threads*/) const override {
    std::vector<Evaluation> out;
    for (const Eigen::VectorXd& z : points) out.push_back(At(z));
    return out;
  }
  Evaluation At(const Eigen::VectorXd& z) const {
    constexpr double kWidth = 0.01;
    Evaluation e = shape_.At(z);  // its constraint
    e.cost = 0.0;
    e.residuals.clear();
    for (int i = 0; i < 3; ++i) {
      const double x = z[i] - shape_.target()[i];
      e.cost += std::abs(x);
      e.residuals.push_back(std::sqrt(2.0 * std::abs(x)));
      e.smooth_residuals.push_back(std::copysign(std::sqrt(2.0 * (std::hypot(x, kWidth) - kWidth)), x));
    }
    for (double g : e.constraints) e.smooth_constraints.push_back(g + 0.05);
    return e;
  }

 private:
  QuadraticProblem shape_;
};

// Two bowls on QuadraticProblem's box, unconstrained: cost = min(10 |z - deep|^2,
// |z - shallow|^2 + 0.5), the narrow deep bowl's bottom 0, the wide shallow one's 0.5;
// residuals of the lower bowl. For the surrogate island's runs, which end in one bowl or
// the other. Built with a stand-in bottom, it has a stand-in for the screening stage
// (Problem::Screening, a quarter of an evaluation each): the same bowls with the shallow
// one's bottom there (below 0, the stand-in ranks the shallow bowl first).
class TwoBowlProblem final : public Problem {
 public:
  TwoBowlProblem() = default;
  explicit TwoBowlProblem(double stand_in_bottom) : has_stand_in_(true), stand_in_bottom_(stand_in_bottom) {}

  Eigen::VectorXd LowerBounds() const override { return shape_->LowerBounds(); }
  Eigen::VectorXd UpperBounds() const override { return shape_->UpperBounds(); }
  Eigen::VectorXd StartPoint() const override { return shape_->StartPoint(); }
  int num_constraints() const override { return 0; }
  int num_residuals() const override { return 3; }
  std::vector<Evaluation> EvaluateBatch(const std::vector<Eigen::VectorXd>& points, int threads) const override {
    std::vector<Evaluation> out;
    for (const Eigen::VectorXd& z : points) out.push_back(At(z));
    shape_->EvaluateBatch(points, threads);  // records the points and the batch sizes
    return out;
  }
  std::unique_ptr<Problem> Screening(double* cost_ratio) const override {
    if (!has_stand_in_) return nullptr;
    *cost_ratio = kStandInCostRatio;
    auto stand_in = std::make_unique<TwoBowlProblem>();
    stand_in->shallow_bottom_ = stand_in_bottom_;
    stand_in->shape_ = stand_in_shape_;  // its points are recorded here, where the test can see them
    return stand_in;
  }
  Evaluation At(const Eigen::VectorXd& z) const {
    Evaluation e;
    const bool deep = InDeepBowl(z);
    const Eigen::Vector3d& c = deep ? kDeep : kShallow;
    e.cost = deep ? DeepBowl(z) : ShallowBowl(z, shallow_bottom_);
    const double scale = deep ? std::sqrt(kDeepCurvature) : 1.0;
    for (int i = 0; i < 3; ++i) e.residuals.push_back(std::sqrt(2.0) * scale * (z[i] - c[i]));
    return e;
  }
  bool InDeepBowl(const Eigen::VectorXd& z) const { return DeepBowl(z) <= ShallowBowl(z, shallow_bottom_); }
  // The stand-in's cost at z.
  double StandInCost(const Eigen::VectorXd& z) const { return std::min(DeepBowl(z), ShallowBowl(z, stand_in_bottom_)); }
  std::vector<Eigen::VectorXd> evaluated() const { return shape_->evaluated(); }
  std::vector<int> batch_sizes() const { return shape_->batch_sizes(); }
  // The points the stand-in was asked for.
  std::vector<Eigen::VectorXd> stand_in_evaluated() const { return stand_in_shape_->evaluated(); }

  static constexpr double kStandInCostRatio = 0.25;

 private:
  inline static const Eigen::Vector3d kDeep{1.5, 1.5, 0.6};
  inline static const Eigen::Vector3d kShallow{4.0, 4.0, 0.9};
  static constexpr double kDeepCurvature = 10.0;
  static double DeepBowl(const Eigen::VectorXd& z) { return kDeepCurvature * (z - kDeep).squaredNorm(); }
  static double ShallowBowl(const Eigen::VectorXd& z, double bottom) { return (z - kShallow).squaredNorm() + bottom; }

  double shallow_bottom_ = 0.5;
  bool has_stand_in_ = false;
  double stand_in_bottom_ = 0.0;
  // The box, and the record of points (their cost unused): the problem's and its stand-in's.
  std::shared_ptr<QuadraticProblem> shape_ = std::make_shared<QuadraticProblem>(kDeep, false);
  std::shared_ptr<QuadraticProblem> stand_in_shape_ = std::make_shared<QuadraticProblem>(kDeep, false);
};

// A problem that answers as `inner` does: the base of the wrappers below and in the tests,
// which override what they change.
class ForwardingProblem : public Problem {
 public:
  explicit ForwardingProblem(const Problem& inner) : inner_(inner) {}
  Eigen::VectorXd LowerBounds() const override { return inner_.LowerBounds(); }
  Eigen::VectorXd UpperBounds() const override { return inner_.UpperBounds(); }
  Eigen::VectorXd StartPoint() const override { return inner_.StartPoint(); }
  int num_constraints() const override { return inner_.num_constraints(); }
  int num_residuals() const override { return inner_.num_residuals(); }
  std::vector<Evaluation> EvaluateBatch(const std::vector<Eigen::VectorXd>& points, int threads) const override {
    return inner_.EvaluateBatch(points, threads);
  }
  std::unique_ptr<Problem> Screening(double* cost_ratio) const override { return inner_.Screening(cost_ratio); }

 protected:
  const Problem& inner_;
};

// A problem that takes `delay` of wall time for each batch it evaluates, its stand-in too.
class SlowProblem final : public ForwardingProblem {
 public:
  SlowProblem(std::unique_ptr<Problem> inner, std::chrono::milliseconds delay)
      : ForwardingProblem(*inner), owned_(std::move(inner)), delay_(delay) {}
  std::vector<Evaluation> EvaluateBatch(const std::vector<Eigen::VectorXd>& points, int threads) const override {
    std::this_thread::sleep_for(delay_);
    return inner_.EvaluateBatch(points, threads);
  }
  std::unique_ptr<Problem> Screening(double* cost_ratio) const override {
    std::unique_ptr<Problem> stand_in = inner_.Screening(cost_ratio);
    return stand_in ? std::make_unique<SlowProblem>(std::move(stand_in), delay_) : nullptr;
  }

 private:
  std::unique_ptr<Problem> owned_;  // inner_
  std::chrono::milliseconds delay_;
};

inline TunerOptions SyntheticOptions() {
  TunerOptions options;
  options.evaluations = 2000;
  options.islands = 2;
  options.local = true;
  options.local_iterations = 15;
  options.seed = 3;
  options.threads = 2;
  return options;
}

}  // namespace tstune::test
