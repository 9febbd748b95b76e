// The trajectory as CSV: one row per recorded instant, columns
//   t, q_1..q_n, dq_1..dq_n, qref_1..qref_n, e_.., tau_.., d_.., dhat_.., s_..
#pragma once

#include <string>

#include "tstune/sim/trajectory.h"

namespace tstune {

std::string TrajectoryToCsv(const Trajectory& trajectory);

}  // namespace tstune
