#include "tstune/io/trajectory_io.h"

#include <cstdio>

namespace tstune {

std::string TrajectoryToCsv(const Trajectory& tr) {
  const int n = tr.dof();
  std::string out = "t";
  const char* names[] = {"q", "dq", "qref", "e", "tau", "d", "dhat", "s"};
  for (const char* name : names) {
    for (int i = 0; i < n; ++i) out += std::string(",") + name + "_" + std::to_string(i + 1);
  }
  out += '\n';
  const Eigen::MatrixXd* columns[] = {&tr.q, &tr.qd, &tr.q_ref, &tr.e, &tr.tau, &tr.d, &tr.d_hat, &tr.s};
  char buffer[32];
  out.reserve(out.size() + static_cast<size_t>(tr.size()) * (1 + 8 * n) * 16);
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
  }
  return out;
}

}  // namespace tstune
