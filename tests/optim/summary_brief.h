// A tuner summary in numbers, for a failing assertion's message in tests that link only
// the optim layer (the worded report is io's BriefReport).
#pragma once

#include <sstream>
#include <string>

#include "tstune/optim/tuner.h"

namespace tstune::test {

inline std::string Brief(const TunerSummary& summary) {
  std::ostringstream out;
  const auto stage = [&](const char* name, const StageSummary& s) {
    if (!s.ran()) return;
    out << name << ": " << s.evaluations << " evaluations, best " << s.best_cost << ", reasons";
    for (const Termination& t : s.terminations) {
      out << " " << static_cast<int>(t.reason) << " (runs " << t.runs << ", searches " << t.searches << ")";
    }
    out << "; ";
  };
  out << "baseline " << summary.initial.cost << "; ";
  stage("screen", summary.screen);
  stage("global", summary.global);
  stage("polish", summary.polish);
  stage("local", summary.local);
  out << "result " << summary.best.cost << (summary.best.feasible() ? "" : " (infeasible)");
  return out.str();
}

}  // namespace tstune::test
