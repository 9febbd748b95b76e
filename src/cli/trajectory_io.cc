#include "cli/trajectory_io.h"

#include <cstdio>
#include <stdexcept>

namespace tstune {

std::vector<std::string> JointNames(const ArmModel& arm) {
  std::vector<std::string> names;
  for (const JointInfo& joint : arm.Joints()) names.push_back(joint.name);
  return names;
}

std::string JointLabel(const std::string& name) {
  const bool numbered = !name.empty() && name.find_first_not_of("0123456789") == std::string::npos;
  return numbered ? "joint " + name : name;
}

void WriteTrajectoryCsv(const Trajectory& tr, const std::vector<std::string>& joint_names,
                        const std::function<void(const std::string&)>& sink) {
  const int n = tr.dof();
  if (static_cast<int>(joint_names.size()) != n) {  // a programmer's error: main reports it as internal
    throw std::logic_error("WriteTrajectoryCsv: " + std::to_string(joint_names.size()) + " joint names for " +
                           std::to_string(n) + " joints");
  }
  std::string out = "t";
  const char* names[] = {"q", "dq", "qref", "e", "tau", "d", "dhat", "s"};
  for (const char* name : names) {
    for (int i = 0; i < n; ++i) out += std::string(",") + name + "_" + joint_names[i];
  }
  out += '\n';
  const Eigen::MatrixXd* columns[] = {&tr.q, &tr.qd, &tr.q_ref, &tr.e, &tr.tau, &tr.d, &tr.d_hat, &tr.s};
  constexpr size_t kChunk = 1 << 16;  // bytes handed to the sink at a time
  out.reserve(kChunk + 4096);
  char buffer[32];
  for (long k = 0; k < tr.size(); ++k) {
    std::snprintf(buffer, sizeof buffer, "%.6f", tr.time[k]);
    out += buffer;
    for (const Eigen::MatrixXd* m : columns) {
      for (int i = 0; i < n; ++i) {
        std::snprintf(buffer, sizeof buffer, ",%.9g", (*m)(i, k));
        out += buffer;
      }
    }
    out += '\n';
    if (out.size() >= kChunk) {
      sink(out);
      out.clear();
    }
  }
  if (!out.empty()) sink(out);
}

std::string TrajectoryToCsv(const Trajectory& tr, const std::vector<std::string>& joint_names) {
  std::string csv;
  WriteTrajectoryCsv(tr, joint_names, [&](const std::string& piece) { csv += piece; });
  return csv;
}

}  // namespace tstune
