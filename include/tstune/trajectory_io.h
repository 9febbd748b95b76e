// The trajectory as CSV: one row per recorded instant, columns
//   t, then per joint i (1-based): q_i, dq_i, qref_i, e_i, tau_i, d_i, dhat_i, s_i
#pragma once

#include <string>

#include "tstune/trajectory.h"

namespace tstune {

std::string TrajectoryToCsv(const Trajectory& trajectory);

}  // namespace tstune
