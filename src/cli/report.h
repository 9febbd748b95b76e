// report.md of a tuning run, with plots rendered by gnuplot (PNG): |e_i| on a log scale
// for baseline and tuned gains (the paper's Figure 4), errors normalised by their peak
// (synchronization made visible), torques, per-joint IAE bars (Figure 5), and best cost
// against evaluations per stage. Without gnuplot the data and .gp scripts are still
// written and the report says how to render them.
#pragma once

#include <string>

namespace tstune::cli {

// Writes DIR/report.md and DIR/report/*; returns the report's path. Throws ConfigError
// when DIR is not a finished tuning run.
std::string WriteReport(const std::string& run_dir);

}  // namespace tstune::cli
