// The trajectory as CSV: one row per recorded instant, columns
//   t, q_1..q_n, dq_1..dq_n, qref_1..qref_n, e_.., tau_.., d_.., dhat_.., s_..
#pragma once

#include <functional>
#include <string>

#include "tstune/sim/trajectory.h"

namespace tstune {

// The CSV handed to sink in pieces of about 64 KiB, in order.
void WriteTrajectoryCsv(const Trajectory& trajectory, const std::function<void(const std::string&)>& sink);
// The whole CSV as one string (small runs, tests).
std::string TrajectoryToCsv(const Trajectory& trajectory);

}  // namespace tstune
