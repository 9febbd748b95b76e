// Progress of a long stage: on a terminal one line rewritten in place (evaluations /
// budget, best cost, rate, time left); otherwise a plain line every 10 % of the budget.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

#include "tstune/optim/tuner.h"

namespace tstune::cli {

class ProgressLine {
 public:
  explicit ProgressLine(std::FILE* out);
  void Update(const TunerProgress& progress);
  // Ends the current line (after a stage).
  void Finish();

 private:
  std::FILE* out_;
  bool terminal_;
  std::string stage_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point last_draw_;
  bool drawn_ = false;
};

}  // namespace tstune::cli
