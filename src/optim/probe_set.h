// A point and, optionally, its central-difference probes: the one place that knows their
// order (the centre first, then for each coordinate i its plus and its minus probe).
// Probes are one-sided at a bound: none leaves the box.
#pragma once

#include <algorithm>
#include <cassert>
#include <vector>

#include <Eigen/Core>

#include "tstune/optim/problem.h"

namespace tstune {

class ProbeSet {
 public:
  // centre is clamped into [lower, upper]; step: the probe distance in each coordinate.
  ProbeSet(const Eigen::VectorXd& centre, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
           const Eigen::VectorXd& step, bool with_probes) {
    const Eigen::VectorXd z = centre.cwiseMax(lower).cwiseMin(upper);
    points_ = {z};
    if (!with_probes) return;
    for (int i = 0; i < z.size(); ++i) {
      Eigen::VectorXd plus = z, minus = z;
      plus[i] = std::min(upper[i], z[i] + step[i]);
      minus[i] = std::max(lower[i], z[i] - step[i]);
      points_.push_back(plus);
      points_.push_back(minus);
    }
  }

  // Every point, in evaluation order.
  const std::vector<Eigen::VectorXd>& points() const { return points_; }
  const Eigen::VectorXd& centre() const { return points_[0]; }
  bool has_probes() const { return points_.size() > 1; }
  int dimension() const { return static_cast<int>(points_[0].size()); }

  // Where, in points() (and in evaluations of them, in the same order), the centre and
  // coordinate i's probes are.
  static size_t CentreAt() { return 0; }
  static size_t PlusAt(int i) { return 1 + 2 * static_cast<size_t>(i); }
  static size_t MinusAt(int i) { return 2 + 2 * static_cast<size_t>(i); }

  // The slope along coordinate i of a quantity that rises by `rise` from the minus to the
  // plus probe: rise / (plus_i - minus_i); 0 where the box has zero width.
  double Slope(int i, double rise) const {
    assert(has_probes());
    const double h = points_[PlusAt(i)][i] - points_[MinusAt(i)][i];
    return h > 0.0 ? rise / h : 0.0;
  }

 private:
  std::vector<Eigen::VectorXd> points_;
};

// A probe set and the evaluations of its points, in its order.
struct ProbedEvaluations {
  ProbeSet probes;
  std::vector<Evaluation> evaluations;

  const Evaluation& centre() const { return evaluations[ProbeSet::CentreAt()]; }
  const Evaluation& plus(int i) const { return evaluations[ProbeSet::PlusAt(i)]; }
  const Evaluation& minus(int i) const { return evaluations[ProbeSet::MinusAt(i)]; }
};

}  // namespace tstune
