#include "tstune/io/tuner_report.h"

#include <cmath>
#include <sstream>

#include "tstune/io/serialization.h"

namespace tstune {

std::string TerminationText(const Termination& t) {
  using Reason = Termination::Reason;
  const std::string rounds = std::to_string(t.rounds) + " round(s)";
  std::string text;
  switch (t.reason) {
    case Reason::kBudgetReached:
      text = "evaluation budget reached";
      if (t.rounds >= 0) text += " after " + rounds;
      if (t.runs > 1) {
        text += " (" + std::to_string(t.runs) + " runs" +
                (t.continued_from >= 0 ? "; the best one continued from evaluation " + std::to_string(t.continued_from)
                                       : "") +
                ")";
      }
      break;
    case Reason::kTimeLimit: text = "time limit reached"; break;
    case Reason::kInterrupted: text = "interrupted"; break;
    case Reason::kStopped: text = "stopped"; break;
    case Reason::kTargetReached: text = "target cost reached"; break;
    case Reason::kConverged: text = "converged"; break;
    case Reason::kConvergedCost: text = "converged (cost tolerance)"; break;
    case Reason::kConvergedParameters: text = "converged (parameter tolerance)"; break;
    case Reason::kSolver:
      text = t.rounds >= 0 ? "augmented Lagrangian, " + rounds + "; last: " + t.detail : t.detail;
      break;
    case Reason::kFailure: text = t.detail; break;
  }
  if (t.searches > 1) text += " (" + std::to_string(t.searches) + " searches)";
  return text;
}

std::string StageTerminationText(const StageSummary& stage) {
  if (!stage.ran()) return "not run";
  std::string text;
  for (const Termination& t : stage.terminations) text += (text.empty() ? "" : "; ") + TerminationText(t);
  return text;
}

nlohmann::json StageSummaryToJson(const StageSummary& s) {
  return {{"termination", StageTerminationText(s)},
          {"evaluations", s.evaluations},
          {"replayed", s.replayed},
          {"best_cost", FiniteOrNull(s.best_cost)},
          {"wall_time", s.wall_time}};
}

std::string BriefReport(const TunerSummary& summary) {
  std::ostringstream out;
  out << "baseline cost " << summary.initial.cost << "; ";
  const StageSummary& screen = summary.screen;
  if (screen.ran()) {
    out << "screening: " << screen.evaluations << " evaluations of the stand-in (" << summary.screen_cost_ratio
        << " each), best " << screen.best_cost << " (" << StageTerminationText(screen) << "), its runs' best "
        << summary.screen_full.best_cost << " in " << summary.screen_full.evaluations << " evaluations; ";
  }
  out << "global: " << summary.global.evaluations << " evaluations, best " << summary.global.best_cost << " ("
      << StageTerminationText(summary.global) << ")";
  if (summary.polish.ran()) {
    out << "; polish: " << summary.polish.evaluations << " evaluations, best " << summary.polish.best_cost << " ("
        << StageTerminationText(summary.polish) << ")";
  }
  if (summary.local.ran()) {
    out << "; local: " << summary.local.evaluations << " evaluations, best " << summary.local.best_cost << " ("
        << StageTerminationText(summary.local) << ")";
  }
  out << "; result " << summary.best.cost << (summary.best.feasible() ? "" : " (infeasible)");
  return out.str();
}

}  // namespace tstune
