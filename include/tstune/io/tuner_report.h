// The tuner's summary in words and as summary.json's stage objects: the optimizer reports
// numbers and reasons (tstune/optim/tuner.h), this unit words them.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "tstune/optim/tuner.h"

namespace tstune {

// "evaluation budget reached (23 runs; the best one continued from evaluation 4620)".
std::string TerminationText(const Termination& termination);
// A stage's terminations joined by "; ", or "not run".
std::string StageTerminationText(const StageSummary& stage);

// {"termination", "evaluations", "replayed", "best_cost" (null when none), "wall_time"}.
nlohmann::json StageSummaryToJson(const StageSummary& stage);

// One line: the baseline cost, each stage that ran with its evaluations, best cost and
// termination, and the result.
std::string BriefReport(const TunerSummary& summary);

}  // namespace tstune
