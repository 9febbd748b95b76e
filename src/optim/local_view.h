// What the local stage's model (Ceres's residuals, the multiplier estimate and updates)
// sees of an evaluation: the problem's smooth stand-ins for its residuals and
// constraints where it has them and they are asked for, else the exact ones. Points are
// still ranked by the exact evaluation (Incumbent, IsBetter); only the model changes.
//
// The smooth constraints are shifted to agree with the exact ones at the stage's start
// (AnchorAt): a soft peak lies above the exact peak by up to a few per cent, and unshifted
// it would put the limit inside the one the global stage's best sits on, so that every
// step Ceres takes from there would look infeasible or lose cost to get clear of it.
#pragma once

#include <cstddef>
#include <vector>

#include "tstune/errors.h"
#include "tstune/optim/problem.h"

namespace tstune {

class LocalView {
 public:
  LocalView(const Problem& problem, bool smooth) : smooth_(smooth && problem.has_smooth_residuals()) {}

  // Constraint offsets: exact - smooth at the start, so that the two agree there.
  void AnchorAt(const Evaluation& start) {
    if (!smooth_) return;
    Check(start);
    offsets_.assign(start.constraints.size(), 0.0);
    for (size_t c = 0; c < offsets_.size(); ++c) offsets_[c] = start.constraints[c] - start.smooth_constraints[c];
  }

  const std::vector<double>& Residuals(const Evaluation& e) const {
    if (!smooth_) return e.residuals;
    Check(e);
    return e.smooth_residuals;
  }
  double Constraint(const Evaluation& e, int c) const {
    if (!smooth_) return e.constraints[c];
    Check(e);
    return e.smooth_constraints[c] + (offsets_.empty() ? 0.0 : offsets_[c]);
  }
  bool smooth() const { return smooth_; }

 private:
  // A history written by a build without smooth stand-ins, resumed in its local stage.
  static void Check(const Evaluation& e) {
    if (e.smooth_residuals.empty()) {
      throw HistoryMismatch(
          "the history's local stage was searched by an earlier build (its evaluations carry no smooth residuals)",
          HistoryMismatch::Advice::kAfreshOrExactResiduals);
    }
  }

  bool smooth_;
  std::vector<double> offsets_;
};

}  // namespace tstune
