// One closed-loop run: plant, sliding-mode controller and observer, integrated with
// fixed-step RK4 in one of two modes (docs/equations.md#simulation-modes).
//
// Numerical trouble is an outcome, not an error: a NaN, a state beyond the bound, or a
// lost actuator ends the run with a status and the time it happened.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "tstune/control/controller.h"
#include "tstune/model/arm_model.h"
#include "tstune/sim/scenario.h"
#include "tstune/sim/trajectory.h"

namespace tstune {

// Runs a whole scenario and returns its trajectory (fixed-size code for 2, 3, 6 and 7
// joints, Eigen::Dynamic for the others).
Trajectory Simulate(std::shared_ptr<const ArmModel> nominal, const ControllerSettings& controller,
                    const Scenario& scenario);

}  // namespace tstune
