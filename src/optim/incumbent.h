// The best point so far, by IsBetter (feasible first, then violation or cost). Ties keep
// the point offered first, so that the order of offers, not timing, decides.
#pragma once

#include <Eigen/Core>

#include "tstune/optim/problem.h"

namespace tstune {

class Incumbent {
 public:
  // Keeps (z, e) when there is no best yet or e is better; true when it was kept.
  bool Offer(const Eigen::VectorXd& z, const Evaluation& e) {
    if (has_best_ && !IsBetter(e, best_)) return false;
    z_ = z;
    best_ = e;
    has_best_ = true;
    return true;
  }
  void Offer(const Incumbent& other) {
    if (other.has_best_) Offer(other.z_, other.best_);
  }
  bool empty() const { return !has_best_; }
  // Only when !empty().
  const Eigen::VectorXd& z() const { return z_; }
  const Evaluation& evaluation() const { return best_; }

 private:
  bool has_best_ = false;
  Eigen::VectorXd z_;
  Evaluation best_;
};

}  // namespace tstune
