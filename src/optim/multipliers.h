// The local stage's first estimate of the augmented Lagrangian's multipliers.
#pragma once

#include <Eigen/Core>

#include "optim/local_view.h"
#include "optim/probe_set.h"

namespace tstune {

// First-order multiplier estimates at a point from its central-difference sweep: for
// each constraint within 5 % of its limit, the lambda >= 0 minimising
// |grad f + G^T lambda| (grad f of 0.5 |r|^2), each at most `cap`. A first round with
// lambda = 0 would leave the limit out of the Gauss-Newton model wherever the hinge is
// off, and Levenberg-Marquardt would waste its iterations on steps across the limit that
// it then rejects. f and g are what the view shows of the evaluations.
Eigen::VectorXd FirstOrderMultipliers(const ProbedEvaluations& sweep, const LocalView& view, double cap);

}  // namespace tstune
