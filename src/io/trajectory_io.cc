#include "tstune/io/trajectory_io.h"

#include <cstdio>

namespace tstune {

void WriteTrajectoryCsv(const Trajectory& tr, const std::function<void(const std::string&)>& sink) {
  const int n = tr.dof();
  std::string out = "t";
  const char* names[] = {"q", "dq", "qref", "e", "tau", "d", "dhat", "s"};
  for (const char* name : names) {
    for (int i = 0; i < n; ++i) out += std::string(",") + name + "_" + std::to_string(i + 1);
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

std::string TrajectoryToCsv(const Trajectory& tr) {
  std::string csv;
  WriteTrajectoryCsv(tr, [&](const std::string& piece) { csv += piece; });
  return csv;
}

}  // namespace tstune
