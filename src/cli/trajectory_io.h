// The trajectory as CSV: one row per recorded instant, columns
//   t, q_<joint>.., dq_<joint>.., qref_.., e_.., tau_.., d_.., dhat_.., s_..
// where <joint> is each joint's name (the URDF's; 1..n for the two-link arm).
#pragma once

#include <functional>
#include <string>

#include <vector>

#include "tstune/model/arm_model.h"
#include "tstune/sim/trajectory.h"

namespace tstune {

// The joints' names, root to tip (column suffixes, table rows, plot legends).
std::vector<std::string> JointNames(const ArmModel& arm);
// "joint 1" for a numbered joint, the name itself otherwise (legends, table headings).
std::string JointLabel(const std::string& name);

// The CSV handed to sink in pieces of about 64 KiB, in order. joint_names: dof() entries.
void WriteTrajectoryCsv(const Trajectory& trajectory, const std::vector<std::string>& joint_names,
                        const std::function<void(const std::string&)>& sink);
// The whole CSV as one string (small runs, tests).
std::string TrajectoryToCsv(const Trajectory& trajectory, const std::vector<std::string>& joint_names);

}  // namespace tstune
