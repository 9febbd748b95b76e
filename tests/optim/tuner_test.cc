// The tuner: it finds a known constrained optimum of a synthetic problem without ever
// leaving the box; on the real cost every simulated gain set is admissible; runs are
// reproducible for a seed whatever the thread count, and a killed or interrupted run
// resumes to the very same gains; divergence costs a finite, graded penalty; bad tuning
// configs are reported as one line naming the field; scenario sets are seeded.
#include "tstune/optim/tuner.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tstune/io/config.h"
#include "tstune/tuning/tuning_cost.h"
#include "tstune/control/gains.h"
#include "tstune/optim/history.h"
#include "io/gains_json.h"
#include "io/json_reader.h"
#include "io/scenario_json.h"
#include "tstune/tuning/parameter_space.h"
#include "io/scenario_set.h"
#include "tstune/io/tuning_config.h"

extern char** environ;

namespace tstune {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kSampled = TSTUNE_SOURCE_DIR "/configs/paper-sampled.json";

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// A history's records, sorted, without their wall-clock field: what must not depend on
// timing or thread count.
std::vector<std::string> SortedLines(const fs::path& path) {
  std::vector<std::string> lines;
  for (const std::string& line : Lines(ReadFile(path))) {
    nlohmann::json record = nlohmann::json::parse(line);
    record.erase("elapsed");
    lines.push_back(record.dump());
  }
  std::sort(lines.begin(), lines.end());
  return lines;
}

long CountNewlines(const fs::path& path) {
  const std::string text = ReadFile(path);
  return static_cast<long>(std::count(text.begin(), text.end(), '\n'));
}

Gains GainsFromJson(const nlohmann::json& j) {
  Gains g;
  for (const char* name : GainNames()) *GainByName(&g, name) = j.at(name).get<double>();
  return g;
}

// A fresh temporary directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "tstune_tuner_XXXXXX").string();
    if (mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    if (!path_.empty()) fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// ----------------------------------------------------------------------------------------
// A synthetic problem: cost = |z - c|^2 over three linear gains, optionally subject to
// g(z) = z0 + z1 - 3 <= 0; it records every point it is asked for.

class QuadraticProblem final : public TuningProblem {
 public:
  QuadraticProblem(const Eigen::Vector3d& target, bool constrained)
      : space_({{"zeta1", 0.5, 5.0, ParameterScale::kLinear},
                {"zeta2", 0.5, 5.0, ParameterScale::kLinear},
                {"p1", 0.52, 0.98, ParameterScale::kLinear}},
               Gains{}),
        target_(target),
        constrained_(constrained) {}

  const ParameterSpace& space() const override { return space_; }
  int num_constraints() const override { return constrained_ ? 1 : 0; }
  int num_residuals() const override { return 3; }
  // terms[i] holds z_i - c_i, so 0.5 |r|^2 = sum (z_i - c_i)^2 = cost.
  void Residuals(const CostEvaluation& e, double* r) const override {
    for (int i = 0; i < 3; ++i) r[i] = std::sqrt(2.0) * e.terms[i];
  }
  std::vector<CostEvaluation> EvaluateBatch(const std::vector<Eigen::VectorXd>& points,
                                            int /*threads*/) const override {
    std::vector<CostEvaluation> out;
    for (const Eigen::VectorXd& z : points) {
      CostEvaluation e;
      for (int i = 0; i < 3; ++i) {
        e.terms[i] = z[i] - target_[i];
        e.cost += e.terms[i] * e.terms[i];
      }
      e.scenario_costs = {e.cost};
      if (constrained_) e.constraints = {z[0] + z[1] - 3.0};
      out.push_back(e);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    evaluated_.insert(evaluated_.end(), points.begin(), points.end());
    return out;
  }

  std::vector<Eigen::VectorXd> evaluated() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return evaluated_;
  }

 private:
  ParameterSpace space_;
  Eigen::Vector3d target_;
  bool constrained_;
  mutable std::mutex mutex_;
  mutable std::vector<Eigen::VectorXd> evaluated_;
};

TunerOptions SyntheticOptions() {
  TunerOptions options;
  options.settings.evaluations = 2000;
  options.settings.islands = 2;
  options.settings.local = true;
  options.settings.local_iterations = 15;
  options.settings.seed = 3;
  options.threads = 2;
  return options;
}

void ExpectEveryPointInsideTheBox(const QuadraticProblem& problem) {
  const Eigen::VectorXd lo = problem.space().LowerBounds(), hi = problem.space().UpperBounds();
  const std::vector<Eigen::VectorXd> points = problem.evaluated();
  ASSERT_FALSE(points.empty());
  int outside = 0;
  for (const Eigen::VectorXd& z : points) {
    ASSERT_EQ(z.size(), 3);
    if ((z.array() < lo.array()).any() || (z.array() > hi.array()).any()) {
      if (++outside <= 5) ADD_FAILURE() << "evaluated outside the box: " << z.transpose();
    }
  }
  EXPECT_EQ(outside, 0) << "of " << points.size() << " evaluated points";
}

// The unconstrained optimum (2.5, 2.5, 0.8) violates z0 + z1 <= 3; the constrained one
// is its projection (1.5, 1.5, 0.8), with cost 1^2 + 1^2 = 2.
const Eigen::Vector3d kBeyondTheConstraint(2.5, 2.5, 0.8);
const Eigen::Vector3d kConstrainedOptimum(1.5, 1.5, 0.8);

TEST(Tuner, FindsTheConstrainedOptimumOfASyntheticProblem) {
  const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/true);
  const TunerOptions options = SyntheticOptions();
  TunerSummary summary;
  Tune(options, problem, &summary);

  ASSERT_EQ(summary.best_z.size(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(summary.best_z[i], kConstrainedOptimum[i], 1e-2) << i;
  EXPECT_TRUE(summary.best.feasible()) << "g = " << summary.best.constraints.at(0);
  EXPECT_LE(summary.best_z[0] + summary.best_z[1] - 3.0, 0.0);
  EXPECT_NEAR(summary.best.cost, 2.0, 2e-3);
  EXPECT_LT(summary.best.cost, summary.initial.cost);
  EXPECT_FALSE(summary.interrupted);
  EXPECT_EQ(summary.global.termination.find("NLopt failure"), std::string::npos)
      << summary.global.termination;
  EXPECT_NE(summary.local.termination, "not run");
  EXPECT_GT(summary.local.evaluations, 0);
  // The budget is the global stage's, over all islands (AUGLAG may overrun it by one
  // evaluation per island: it evaluates its subproblem's result once more).
  EXPECT_LE(summary.global.evaluations, options.settings.evaluations + options.settings.islands);
  EXPECT_GT(summary.global.evaluations, options.settings.evaluations / 2);
  ExpectEveryPointInsideTheBox(problem);
}

// The local stage's augmented Lagrangian (src/tuner.cc) carries the global stage's point,
// feasible but 0.04 short of the optimum along the limit, onto the limit: a plain penalty
// made Levenberg-Marquardt crawl there (15 iterations got 2.00818 -> 2.0035).
TEST(Tuner, LocalStageRefinesOntoAnActiveConstraint) {
  const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/true);
  TunerSummary summary;
  Tune(SyntheticOptions(), problem, &summary);
  ASSERT_EQ(summary.best_z.size(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(summary.best_z[i], kConstrainedOptimum[i], 1e-2) << i;
  EXPECT_TRUE(summary.best.feasible());
  EXPECT_LT(summary.best.cost, summary.global.best_cost - 1e-3) << summary.BriefReport();
}

TEST(Tuner, LocalStageRefinesWhenTheConstraintIsInactive) {
  // Optimum (1, 1.2, 0.8) is strictly feasible: the global stage gets near, Ceres exact.
  const QuadraticProblem problem(Eigen::Vector3d(1.0, 1.2, 0.8), /*constrained=*/true);
  TunerSummary summary;
  Tune(SyntheticOptions(), problem, &summary);
  ASSERT_EQ(summary.best_z.size(), 3);
  EXPECT_NEAR(summary.best_z[0], 1.0, 1e-6);
  EXPECT_NEAR(summary.best_z[1], 1.2, 1e-6);
  EXPECT_NEAR(summary.best_z[2], 0.8, 1e-6);
  EXPECT_TRUE(summary.best.feasible());
  EXPECT_LE(summary.best.cost, summary.global.best_cost);
  EXPECT_LT(summary.best.cost, 1e-10);
  ExpectEveryPointInsideTheBox(problem);
}

TEST(Tuner, GlobalBudgetIsRespected) {
  for (const bool constrained : {false, true}) {
    for (const long budget : {4L, 7L, 40L, 400L}) {
      const QuadraticProblem problem(kBeyondTheConstraint, constrained);
      TunerOptions options = SyntheticOptions();
      options.settings.evaluations = budget;
      options.settings.local = false;
      TunerSummary summary;
      Tune(options, problem, &summary);
      // NLopt's maxeval is not strict (CRS2 and AUGLAG overrun it by a few evaluations).
      EXPECT_LE(summary.global.evaluations, 1.1 * budget + 2 * options.settings.islands)
          << "budget " << budget << (constrained ? ", constrained" : "");
      EXPECT_GE(summary.global.evaluations, options.settings.islands);
      EXPECT_EQ(summary.local.termination, "not run");
      EXPECT_EQ(static_cast<long>(problem.evaluated().size()), 1 + summary.global.evaluations);
    }
  }
}

// BUG (src/tuner.cc, RunIsland, line 218-220): with constraints the island runs AUGLAG,
// which spends one evaluation at x0 and then gives its subsidiary optimiser
// maxeval - nevals evaluations. When an island's share is 1 (tuning.global.evaluations
// < 2 islands, e.g. --budget 2 or 3 with 2 islands; tuning_config.cc:113 accepts it),
// that is 0, which NLopt reads as "no limit": CRS2 then runs until its ftol_rel (1e-6),
// here ~750-1400 evaluations; on the real cost `tstune tune configs/paper-sampled.json
// --budget 2` ran thousands of simulations.
TEST(Tuner, TinyBudgetWithConstraintsIsRespected) {
  for (const long budget : {2L, 3L}) {
    const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/true);
    TunerOptions options = SyntheticOptions();
    options.settings.evaluations = budget;
    options.settings.local = false;
    TunerSummary summary;
    Tune(options, problem, &summary);
    EXPECT_LE(summary.global.evaluations, 1.1 * budget + 2 * options.settings.islands) << "budget " << budget;
  }
}

TEST(Tuner, StopsOnTheBoundWhenTheOptimumIsOutsideTheBox) {
  // Optimum (0.2, 6, 1.2): below zeta1's lower bound, above zeta2's and p1's upper ones.
  const QuadraticProblem problem(Eigen::Vector3d(0.2, 6.0, 1.2), /*constrained=*/false);
  TunerSummary summary;
  Tune(SyntheticOptions(), problem, &summary);

  ASSERT_EQ(summary.best_z.size(), 3);
  EXPECT_NEAR(summary.best_z[0], 0.5, 1e-3);
  EXPECT_NEAR(summary.best_z[1], 5.0, 1e-3);
  EXPECT_NEAR(summary.best_z[2], 0.98, 1e-3);
  EXPECT_TRUE(summary.best.feasible());
  EXPECT_TRUE(summary.best.constraints.empty());
  // The local stage must not push the result past a bound either.
  const Gains g = problem.space().ToGains(summary.best_z);
  EXPECT_GE(g.zeta1, 0.5);
  EXPECT_LE(g.zeta2, 5.0);
  EXPECT_LE(g.p1, 0.98);
  ExpectEveryPointInsideTheBox(problem);
}

TEST(Tuner, SameSeedSameResultInProcess) {
  const QuadraticProblem a(Eigen::Vector3d(2.5, 2.5, 0.8), true), b(Eigen::Vector3d(2.5, 2.5, 0.8), true);
  TunerOptions options = SyntheticOptions();
  options.settings.evaluations = 300;
  TunerSummary first, second;
  Tune(options, a, &first);
  options.threads = 1;  // islands one after another
  Tune(options, b, &second);
  EXPECT_EQ(first.best_z, second.best_z);
  EXPECT_EQ(first.best.cost, second.best.cost);
  EXPECT_EQ(a.evaluated().size(), b.evaluated().size());
}

TEST(IsBetter, FeasibleFirstThenViolationThenCost) {
  CostEvaluation feasible_high, feasible_low, slightly_infeasible, very_infeasible;
  feasible_high.cost = 5.0;
  feasible_high.constraints = {-0.1};
  feasible_low.cost = 4.0;
  feasible_low.constraints = {0.0};  // on the boundary counts as feasible
  slightly_infeasible.cost = 0.5;
  slightly_infeasible.constraints = {0.01};
  very_infeasible.cost = 0.1;
  very_infeasible.constraints = {0.5};
  EXPECT_TRUE(IsBetter(feasible_low, feasible_high));
  EXPECT_FALSE(IsBetter(feasible_high, feasible_low));
  EXPECT_TRUE(IsBetter(feasible_high, slightly_infeasible));
  EXPECT_FALSE(IsBetter(slightly_infeasible, feasible_high));
  EXPECT_TRUE(IsBetter(slightly_infeasible, very_infeasible));
  EXPECT_FALSE(IsBetter(very_infeasible, slightly_infeasible));
  EXPECT_FALSE(IsBetter(feasible_low, feasible_low));
}

// ----------------------------------------------------------------------------------------
// The real cost.

Config SampledConfig(const std::vector<std::string>& overrides) {
  return LoadConfig(kSampled, "", overrides, nullptr);
}

TEST(TunerOnTheRealCost, EveryEvaluatedGainSetIsAdmissible) {
  const Config config = SampledConfig({"scenario.duration=3"});
  TuningSettings settings = ParseTuningSettings(config.tuning);
  settings.parameters = ParameterSpace::DefaultParameters();
  settings.evaluations = 24;
  settings.local_iterations = 2;
  const ParameterSpace space(settings.parameters, config.controller.gains);
  const TuningCost cost(config.arm, config.controller, config.scenarios, config.metrics, settings.cost,
                        settings.constraints, space, 2);
  TempDir dir;
  ASSERT_FALSE(dir.path().empty());
  TunerSummary summary;
  {
    EvaluationLog log(dir / "history.jsonl", /*resume=*/false);
    TunerOptions options;
    options.settings = settings;
    options.threads = 2;
    options.log = &log;
    Tune(options, cost, &summary);
  }
  const Eigen::VectorXd lo = space.LowerBounds(), hi = space.UpperBounds();
  const std::vector<std::string> lines = Lines(ReadFile(dir / "history.jsonl"));
  // Every evaluation is on record: the initial point, the global and the local stage.
  EXPECT_EQ(static_cast<long>(lines.size()), 1 + summary.global.evaluations + summary.local.evaluations);
  EXPECT_GT(summary.local.evaluations, 0);
  std::map<std::string, int> stages;
  for (size_t k = 0; k < lines.size(); ++k) {
    const nlohmann::json line = nlohmann::json::parse(lines[k]);
    ++stages[line.at("stage").get<std::string>()];
    const Gains gains = GainsFromJson(line.at("gains"));
    std::string error;
    EXPECT_TRUE(ValidateGains(gains, &error)) << "line " << k << ": " << error;
    const std::vector<double> z = line.at("z").get<std::vector<double>>();
    ASSERT_EQ(static_cast<int>(z.size()), space.dimension()) << "line " << k;
    for (int i = 0; i < space.dimension(); ++i) {
      EXPECT_GE(z[i], lo[i]) << "line " << k << ", " << settings.parameters[i].name;
      EXPECT_LE(z[i], hi[i]) << "line " << k << ", " << settings.parameters[i].name;
    }
    // The recorded gains are the ones z maps to, and each lies within its own bounds.
    const Eigen::VectorXd zv = Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()));
    EXPECT_EQ(line.at("gains"), GainsToJson(space.ToGains(zv))) << "line " << k;
    for (const TunedParameter& p : settings.parameters) {
      const double v = GainByName(gains, p.name);
      EXPECT_GE(v, p.lower) << "line " << k << ", " << p.name;
      EXPECT_LE(v, p.upper) << "line " << k << ", " << p.name;
    }
    EXPECT_TRUE(std::isfinite(line.at("cost").get<double>())) << "line " << k;
  }
  EXPECT_EQ(stages["initial"], 1);
  EXPECT_EQ(stages["global"], summary.global.evaluations);
  EXPECT_EQ(stages["local"], summary.local.evaluations);
  // The result is never worse than the baseline it started from.
  EXPECT_FALSE(IsBetter(summary.initial, summary.best));
}

// The gains of the box corner gamma2 = gamma3 = 100: the forward-Euler observer step
// Ts gamma2 gamma3 = 10 > 2 is unstable, so the sampled loop blows up.
Eigen::VectorXd DivergentPoint(const ParameterSpace& space) {
  Gains g = space.base();
  g.gamma2 = 100.0;
  g.gamma3 = 100.0;
  return space.FromGains(g);
}

TEST(TuningCost, DivergenceCostsAFinitePenaltyAndHasAStatus) {
  const Config config = SampledConfig({"scenario.duration=3"});
  TuningSettings settings = ParseTuningSettings(config.tuning);
  settings.constraints.torque_peak_max_relative = 1.2;
  const ParameterSpace space(ParameterSpace::DefaultParameters(), config.controller.gains);
  const TuningCost cost(config.arm, config.controller, config.scenarios, config.metrics, settings.cost,
                        settings.constraints, space, 2);
  ASSERT_EQ(cost.baseline().at(0).status, SimulationStatus::kCompleted);

  const Eigen::VectorXd z = DivergentPoint(space);
  const CostEvaluation e = cost.Evaluate(z, 2);
  EXPECT_TRUE(std::isfinite(e.cost));
  EXPECT_GE(e.cost, settings.cost.failure_penalty);
  EXPECT_LE(e.cost, 2.0 * settings.cost.failure_penalty);
  EXPECT_EQ(e.failures, 1);
  for (double t : e.terms) EXPECT_TRUE(std::isfinite(t));
  for (double g : e.constraints) EXPECT_FALSE(std::isnan(g));
  EXPECT_FALSE(e.feasible()) << "a diverged run must not pass the peak-torque constraint";
  std::vector<double> r(cost.num_residuals());
  cost.Residuals(e, r.data());
  for (double x : r) EXPECT_TRUE(std::isfinite(x));

  const std::vector<Metrics> metrics = cost.MetricsFor(space.ToGains(z), 2);
  ASSERT_EQ(metrics.size(), 1u);
  EXPECT_TRUE(metrics[0].status == SimulationStatus::kStateBoundExceeded ||
              metrics[0].status == SimulationStatus::kNonFinite)
      << SimulationStatusToString(metrics[0].status);
  EXPECT_LT(metrics[0].failure_time, 3.0);
  // The graded penalty: failure_penalty * (2 - t_fail / T).
  EXPECT_NEAR(e.cost, settings.cost.failure_penalty * (2.0 - metrics[0].failure_time / 3.0),
              1e-9 * settings.cost.failure_penalty);
}

TEST(TuningCost, AnEarlierFailureCostsMore) {
  // Both scenarios leave |q1| <= 0.6: "early" starts outside (q1(0) = 1), "late" starts
  // inside and fails when the reference 0.5 + 0.14 sin(0.5 t) carries q1 past 0.6.
  nlohmann::json document = LoadJsonFile(kSampled);
  ApplyOverride(&document, "scenario.duration=3");
  ApplyOverride(&document, "scenario.state_bound=0.6");
  document["scenario_set"] = {
      {"list",
       {{{"name", "early"}}, {{"name", "late"}, {"initial_state", {{"q", {0.55, 0.0}}}}}}}};
  const Config config = ParseConfig(document);
  ASSERT_EQ(config.scenarios.size(), 2u);
  const TuningSettings settings = ParseTuningSettings(config.tuning);
  const ParameterSpace space(ParameterSpace::DefaultParameters(), config.controller.gains);
  const TuningCost cost(config.arm, config.controller, config.scenarios, config.metrics, settings.cost,
                        settings.constraints, space, 2);
  const std::vector<Metrics> metrics = cost.MetricsFor(config.controller.gains, 2);
  for (const Metrics& m : metrics) {
    EXPECT_EQ(m.status, SimulationStatus::kStateBoundExceeded) << SimulationStatusToString(m.status);
  }
  EXPECT_LT(metrics[0].failure_time, 0.01);
  EXPECT_GT(metrics[1].failure_time, metrics[0].failure_time + 0.5);

  const CostEvaluation e = cost.Evaluate(space.FromGains(config.controller.gains), 2);
  EXPECT_EQ(e.failures, 2);
  ASSERT_EQ(e.scenario_costs.size(), 2u);
  EXPECT_GT(e.scenario_costs[0], e.scenario_costs[1]);
  EXPECT_GE(e.scenario_costs[1], settings.cost.failure_penalty);
  EXPECT_LE(e.scenario_costs[0], 2.0 * settings.cost.failure_penalty);
  EXPECT_TRUE(std::isfinite(e.cost));
  EXPECT_NEAR(e.cost, 0.5 * (e.scenario_costs[0] + e.scenario_costs[1]), 1e-9 * e.cost);
}

// ----------------------------------------------------------------------------------------
// The tune command end to end.

struct Result {
  int exit_code = -1;
  bool signaled = false;
  int signal = 0;
  std::string out, err;
};

Result Wait(pid_t pid, const std::string& out_path, const std::string& err_path) {
  int status = 0;
  Result r;
  if (waitpid(pid, &status, 0) == pid) {
    if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) {
      r.signaled = true;
      r.signal = WTERMSIG(status);
    }
  }
  r.out = ReadFile(out_path);
  r.err = ReadFile(err_path);
  return r;
}

// Starts the binary with arguments, stdout and stderr to files; returns its pid.
pid_t Start(const std::vector<std::string>& arguments, const std::string& out_path,
            const std::string& err_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all = {TSTUNE_BINARY};
  all.insert(all.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, TSTUNE_BINARY, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return error == 0 ? pid : -1;
}

Result RunTstune(const std::vector<std::string>& arguments, const TempDir& logs) {
  const pid_t pid = Start(arguments, logs / "stdout.txt", logs / "stderr.txt");
  if (pid < 0) return Result();
  return Wait(pid, logs / "stdout.txt", logs / "stderr.txt");
}

std::string Describe(const Result& r) {
  return "exit " + std::to_string(r.exit_code) + (r.signaled ? " signal " + std::to_string(r.signal) : "") +
         "\nstderr: " + r.err;
}

// The tune command of these tests: short scenarios, a small budget.
std::vector<std::string> TuneArguments(long budget, long seed, int threads, const std::string& out,
                                       int local_iterations = 2) {
  return {"tune",      kSampled,
          "--budget",  std::to_string(budget),
          "--set",     "scenario.duration=3",
          "--set",     "tuning.local.iterations=" + std::to_string(local_iterations),
          "--seed",    std::to_string(seed),
          "--threads", std::to_string(threads),
          "--out",     out,
          "--no-report"};
}

nlohmann::json TunedGains(const std::string& dir) {
  const std::string text = ReadFile(fs::path(dir) / "gains.json");
  if (text.empty()) return nlohmann::json();
  return nlohmann::json::parse(text).at("gains");
}

// Exact equality of every gain (doubles written with round-trip precision).
void ExpectSameGains(const nlohmann::json& a, const nlohmann::json& b) {
  ASSERT_TRUE(a.is_object()) << a;
  ASSERT_TRUE(b.is_object()) << b;
  for (const char* name : GainNames()) {
    ASSERT_TRUE(a.contains(name) && b.contains(name)) << name;
    EXPECT_EQ(a.at(name).get<double>(), b.at(name).get<double>()) << name;
  }
}

TEST(TuneCommand, SameSeedSameGainsWhateverTheThreads) {
  TempDir dir;
  ASSERT_FALSE(dir.path().empty());
  const Result a = RunTstune(TuneArguments(16, 5, 2, dir / "a"), dir);
  ASSERT_EQ(a.exit_code, 0) << Describe(a);
  const Result b = RunTstune(TuneArguments(16, 5, 2, dir / "b"), dir);
  ASSERT_EQ(b.exit_code, 0) << Describe(b);
  const Result c = RunTstune(TuneArguments(16, 5, 1, dir / "c"), dir);
  ASSERT_EQ(c.exit_code, 0) << Describe(c);
  const Result d = RunTstune(TuneArguments(16, 6, 2, dir / "d"), dir);
  ASSERT_EQ(d.exit_code, 0) << Describe(d);

  const nlohmann::json ga = TunedGains(dir / "a");
  ExpectSameGains(ga, TunedGains(dir / "b"));
  ExpectSameGains(ga, TunedGains(dir / "c"));
  EXPECT_NE(ga, TunedGains(dir / "d")) << "another seed must search elsewhere";
  // The whole histories agree too, line for line (in any order: islands run in parallel).
  EXPECT_EQ(SortedLines(dir / "a/history.jsonl"), SortedLines(dir / "b/history.jsonl"));
  EXPECT_EQ(SortedLines(dir / "a/history.jsonl"), SortedLines(dir / "c/history.jsonl"));
  EXPECT_NE(SortedLines(dir / "a/history.jsonl"), SortedLines(dir / "d/history.jsonl"));
  std::string error;
  EXPECT_TRUE(ValidateGains(GainsFromJson(ga), &error)) << error;
}

// Interrupted runs: budget 40 leaves time to stop the run after a few evaluations; 8
// local iterations leave time to stop it in the local stage too (its first Jacobian
// appends 29 lines at once, then each trial step one).
constexpr long kResumeBudget = 40;
constexpr long kResumeSeed = 11;
constexpr int kResumeIterations = 8;
// Lines of history.jsonl once the global stage is over: the initial point and the budget
// (AUGLAG may add one per island).
constexpr long kGlobalLines = 1 + kResumeBudget;

// The gains of the uninterrupted run, computed once for all tests that compare with it.
const nlohmann::json& UninterruptedGains() {
  static const nlohmann::json gains = [] {
    TempDir dir;
    const Result r = RunTstune(TuneArguments(kResumeBudget, kResumeSeed, 2, dir / "run", kResumeIterations), dir);
    if (r.exit_code != 0) {
      ADD_FAILURE() << "uninterrupted run: " << Describe(r);
      return nlohmann::json();
    }
    return TunedGains(dir / "run");
  }();
  return gains;
}

// Starts the resume-test command into out and stops it with sig once history.jsonl has
// at least min_lines lines. Returns the stopped process's result.
Result StartAndStop(const TempDir& dir, const std::string& out, int sig, long min_lines) {
  const pid_t pid = Start(TuneArguments(kResumeBudget, kResumeSeed, 2, out, kResumeIterations), dir / "bg_stdout.txt",
                          dir / "bg_stderr.txt");
  if (pid < 0) {
    ADD_FAILURE() << "cannot start " << TSTUNE_BINARY;
    return Result();
  }
  const fs::path history = fs::path(out) / "history.jsonl";
  bool ended = false;
  for (int poll = 0; poll < 12000; ++poll) {  // at most 60 s
    if (fs::exists(history) && CountNewlines(history) >= min_lines) break;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      ended = true;
      ADD_FAILURE() << "the run ended before it could be stopped";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (ended) return Result();
  kill(pid, sig);
  return Wait(pid, dir / "bg_stdout.txt", dir / "bg_stderr.txt");
}

// Kills the run once history.jsonl has min_lines lines, resumes it, and compares the
// gains with the uninterrupted run's; returns the resumed run's summary.json.
nlohmann::json KillAndResume(long min_lines) {
  const nlohmann::json& reference = UninterruptedGains();
  if (!reference.is_object()) {
    ADD_FAILURE() << "no uninterrupted reference";
    return nlohmann::json();
  }
  TempDir dir;
  const std::string out = dir / "run";
  const Result killed = StartAndStop(dir, out, SIGKILL, min_lines);
  EXPECT_TRUE(killed.signaled && killed.signal == SIGKILL) << Describe(killed);
  EXPECT_FALSE(fs::exists(fs::path(out) / "gains.json"));
  const long recorded = CountNewlines(fs::path(out) / "history.jsonl");
  EXPECT_GE(recorded, min_lines);

  const Result resumed = RunTstune({"tune", "--resume", out, "--threads", "2", "--no-report"}, dir);
  EXPECT_EQ(resumed.exit_code, 0) << Describe(resumed);
  EXPECT_THAT(resumed.out, HasSubstr("resuming: " + std::to_string(recorded) + " evaluations on record"));
  ExpectSameGains(TunedGains(out), reference);
  nlohmann::json summary = nlohmann::json::parse(ReadFile(fs::path(out) / "summary.json"));
  // Every recorded evaluation was replayed, none simulated again.
  EXPECT_EQ(1 + summary.at("global").at("replayed").get<long>() + summary.at("local").at("replayed").get<long>(),
            recorded);
  summary["recorded"] = recorded;
  return summary;
}

TEST(TuneCommand, KilledInTheGlobalStageAndResumedEqualsUninterrupted) {
  const nlohmann::json summary = KillAndResume(8);
  ASSERT_TRUE(summary.is_object());
  EXPECT_LT(summary.at("recorded").get<long>(), kGlobalLines) << "killed too late for this test";
  EXPECT_EQ(summary.at("local").at("replayed").get<long>(), 0);
}

TEST(TuneCommand, KilledInTheLocalStageAndResumedEqualsUninterrupted) {
  const nlohmann::json summary = KillAndResume(kGlobalLines + 3);
  ASSERT_TRUE(summary.is_object());
  EXPECT_GE(summary.at("global").at("replayed").get<long>(), kResumeBudget);
  EXPECT_GT(summary.at("local").at("replayed").get<long>(), 0);
}

TEST(TuneCommand, InterruptedExitsWith130AndResumes) {
  const nlohmann::json& reference = UninterruptedGains();
  ASSERT_TRUE(reference.is_object());
  TempDir dir;
  const std::string out = dir / "run";
  const Result interrupted = StartAndStop(dir, out, SIGINT, 8);
  EXPECT_FALSE(interrupted.signaled) << Describe(interrupted);
  EXPECT_EQ(interrupted.exit_code, 130) << Describe(interrupted);
  EXPECT_THAT(interrupted.err, HasSubstr("--resume " + out));
  EXPECT_FALSE(fs::exists(fs::path(out) / "gains.json")) << "an interrupted run has no result";
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(fs::path(out) / "summary.json"));
  EXPECT_TRUE(summary.at("interrupted").get<bool>());

  // One thread on resume: the thread count is not part of the run's identity.
  const Result resumed = RunTstune({"tune", "--resume", out, "--threads", "1", "--no-report"}, dir);
  ASSERT_EQ(resumed.exit_code, 0) << Describe(resumed);
  ExpectSameGains(TunedGains(out), reference);
}

TEST(TuneCommand, ResumesAHistoryWithATornLastLine) {
  const nlohmann::json& reference = UninterruptedGains();
  ASSERT_TRUE(reference.is_object());
  TempDir dir;
  const std::string out = dir / "run";
  const Result killed = StartAndStop(dir, out, SIGKILL, 8);
  ASSERT_TRUE(killed.signaled) << Describe(killed);
  const fs::path history = fs::path(out) / "history.jsonl";
  const long complete = CountNewlines(history);
  {
    std::ofstream append(history, std::ios::app);
    append << R"({"stage": "global", "island": 1, "index": 99, "z": [0.1, 0.)";
  }
  const Result resumed = RunTstune({"tune", "--resume", out, "--threads", "2", "--no-report"}, dir);
  ASSERT_EQ(resumed.exit_code, 0) << Describe(resumed);
  EXPECT_THAT(resumed.out, HasSubstr("resuming: " + std::to_string(complete) + " evaluations on record"));
  ExpectSameGains(TunedGains(out), reference);
  // The torn tail was cut: every line of the history is whole JSON now.
  const std::string text = ReadFile(history);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  for (const std::string& line : Lines(text)) {
    EXPECT_NO_THROW(EvaluationRecordFromJson(nlohmann::json::parse(line))) << line;
  }
}

// A bad invocation: exit 2, one line on stderr with every piece, no gains.json.
void ExpectBadTune(const std::vector<std::string>& extra, std::initializer_list<std::string> pieces) {
  TempDir dir;
  const std::string out = dir / "out";
  // Should a bad config pass anyway, the run stays short.
  std::vector<std::string> arguments = {"tune", kSampled, "--set", "tuning.global.evaluations=4", "--set",
                                        "scenario.duration=0.5", "--threads", "1", "--out", out,
                                        "--no-report"};
  arguments.insert(arguments.end(), extra.begin(), extra.end());
  std::string shown;
  for (const std::string& e : extra) shown += e + " ";
  const Result r = RunTstune(arguments, dir);
  EXPECT_EQ(r.exit_code, 2) << shown << Describe(r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << shown << Describe(r);
  for (const std::string& piece : pieces) EXPECT_THAT(r.err, HasSubstr(piece)) << shown;
  EXPECT_FALSE(fs::exists(fs::path(out) / "gains.json")) << shown;
  EXPECT_FALSE(fs::exists(fs::path(out) / "history.jsonl")) << shown;
}

TEST(TuneCommand, BadTuningConfigsNameTheField) {
  ExpectBadTune({"--set", "tuning.global.algorithm=FOO"}, {"tuning.global.algorithm", "FOO"});
  ExpectBadTune({"--set", "tuning.global.algorithm=GD_STOGO"}, {"tuning.global.algorithm"});
  ExpectBadTune({"--set", "tuning.weights.iae=-1"}, {"tuning.weights.iae", ">= 0"});
  ExpectBadTune({"--set", "tuning.parameters.zeta1.max=-1"}, {"tuning.parameters.zeta1.max"});
  ExpectBadTune({"--set", "tuning.global.evaluations=0"}, {"tuning.global.evaluations"});
  ExpectBadTune({"--set", "tuning.bogus=1"}, {"tuning.bogus", "unknown key"});
  ExpectBadTune({"--set", "scenario_set.generate.count=0"}, {"scenario_set.generate.count"});
  ExpectBadTune({"--set", "tuning.local.fd_step=0.5"}, {"tuning.local.fd_step"});
  // Algorithms that would crash (MLSL, AUGLAG without a local optimizer) or leave the box
  // (NEWUOA) are not accepted.
  ExpectBadTune({"--set", "tuning.global.algorithm=GN_MLSL"}, {"tuning.global.algorithm", "GN_CRS2_LM"});
  ExpectBadTune({"--set", "tuning.global.algorithm=LN_NEWUOA"}, {"tuning.global.algorithm"});
  ExpectBadTune({"--set", "tuning.global.algorithm=LN_AUGLAG"}, {"tuning.global.algorithm"});
}

// An exception thrown inside the local stage (a failed history write, a bad replay) must
// not cross Ceres: Tune rethrows it, with its message, after the solver has stopped.
class ThrowingInLocalStage final : public TuningProblem {
 public:
  explicit ThrowingInLocalStage(const QuadraticProblem& inner) : inner_(inner) {}
  const ParameterSpace& space() const override { return inner_.space(); }
  int num_constraints() const override { return inner_.num_constraints(); }
  int num_residuals() const override { return inner_.num_residuals(); }
  void Residuals(const CostEvaluation& e, double* r) const override { inner_.Residuals(e, r); }
  std::vector<CostEvaluation> EvaluateBatch(const std::vector<Eigen::VectorXd>& points, int threads) const override {
    // The global stage asks one point at a time; the local stage's Jacobian asks 2d + 1.
    if (points.size() > 1) throw std::runtime_error("disk full");
    return inner_.EvaluateBatch(points, threads);
  }

 private:
  const QuadraticProblem& inner_;
};

// On configs/robust.json the paper gains leave a joint unconverged on some scenarios
// (infinite baseline spread): the normaliser falls back to the floor, and no term, cost or
// residual is NaN or infinite.
TEST(TuningCost, BaselineWithoutFiniteNormalisersStillGivesFiniteCosts) {
  const Config config = LoadConfig(TSTUNE_SOURCE_DIR "/configs/robust.json", "", {}, nullptr);
  const TuningSettings settings = ParseTuningSettings(config.tuning);
  const ParameterSpace space(settings.parameters, config.controller.gains);
  const TuningCost cost(config.arm, config.controller, config.scenarios, config.metrics, settings.cost,
                        settings.constraints, space, 2);
  int unconverged = 0;
  for (const Metrics& b : cost.baseline()) unconverged += std::isinf(b.sync_spread);
  ASSERT_GT(unconverged, 0) << "the premise: some baseline spread is infinite";
  const nlohmann::json tuned = LoadJsonFile(TSTUNE_SOURCE_DIR "/configs/tuned/robust.json");
  const Gains gains = ParseGains(JsonReader(tuned.at("gains"), "gains"), config.controller.gains);
  const CostEvaluation e = cost.Evaluate(space.FromGains(gains), 2);
  EXPECT_TRUE(std::isfinite(e.cost));
  EXPECT_EQ(e.failures, 0);
  for (const auto& terms : e.scenario_terms) {
    for (double t : terms) EXPECT_TRUE(std::isfinite(t));
  }
  std::vector<double> r(cost.num_residuals());
  cost.Residuals(e, r.data());
  for (double x : r) EXPECT_TRUE(std::isfinite(x));
}

TEST(Tuner, ExceptionInTheLocalStageIsRethrownNotLost) {
  const QuadraticProblem quadratic(Eigen::Vector3d(1.0, 1.2, 0.8), /*constrained=*/false);
  const ThrowingInLocalStage problem(quadratic);
  TunerOptions options = SyntheticOptions();
  options.settings.evaluations = 40;
  TunerSummary summary;
  try {
    Tune(options, problem, &summary);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full");
  }
}

// Regression (fixed in 72d71e6): in Require(GainSatisfiesRule(name, v, &rule), field, v,
// "satisfy " + rule) GCC built "satisfy " + rule before GainSatisfiesRule filled rule, so
// the message ended in "must satisfy " with no rule.
TEST(TuneCommand, BadParameterBoundNamesTheRule) {
  ExpectBadTune({"--set", "tuning.parameters.p1.min=0.4"}, {"tuning.parameters.p1.min", "0.5 < p1 < 1"});
  ExpectBadTune({"--set", "tuning.parameters.g2.max=0.9"}, {"tuning.parameters.g2.max", "g2 > 1"});
}

TEST(TuneCommand, ResumeOfAMissingDirectory) {
  TempDir dir;
  const std::string missing = dir / "no-such-run";
  const Result r = RunTstune({"tune", "--resume", missing, "--threads", "1"}, dir);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << Describe(r);
  EXPECT_THAT(r.err, HasSubstr(missing));
  EXPECT_FALSE(fs::exists(fs::path(missing) / "gains.json"));
}

TEST(TuneCommand, ReplaysARunOfTheSameConfigAndRefusesAnother) {
  TempDir dir;
  const std::string out = dir / "run";
  // Budget 4, not 2: see TinyBudgetWithConstraintsIsRespected.
  std::vector<std::string> quick = {"tune", kSampled, "--budget", "4", "--set", "scenario.duration=0.5",
                                    "--set", "tuning.local.enabled=false", "--threads", "1",
                                    "--out", out, "--no-report"};
  const Result first = RunTstune(quick, dir);
  ASSERT_EQ(first.exit_code, 0) << Describe(first);
  const std::string gains = ReadFile(fs::path(out) / "gains.json");
  const std::string history = ReadFile(fs::path(out) / "history.jsonl");
  const std::string first_summary = ReadFile(fs::path(out) / "summary.json");
  ASSERT_FALSE(gains.empty());

  // The same config again: replayed from the history, nothing simulated anew.
  const Result again = RunTstune(quick, dir);
  ASSERT_EQ(again.exit_code, 0) << Describe(again);
  EXPECT_THAT(again.out, HasSubstr("replaying"));
  EXPECT_EQ(ReadFile(fs::path(out) / "history.jsonl"), history);
  EXPECT_EQ(TunedGains(out), nlohmann::json::parse(gains)["gains"]);
  // The replay reports the original run's wall time from the record, not its own.
  const double original_wall = nlohmann::json::parse(first_summary)["global"]["wall_time"].get<double>();
  const double replayed_wall =
      nlohmann::json::parse(ReadFile(fs::path(out) / "summary.json"))["global"]["wall_time"].get<double>();
  ASSERT_GT(original_wall, 0.0);
  EXPECT_GT(replayed_wall, 0.9 * original_wall);
  EXPECT_LT(replayed_wall, original_wall + 1.0);

  // Another config (another seed) into the same directory: refused, files untouched.
  quick.push_back("--seed");
  quick.push_back("9");
  const Result other = RunTstune(quick, dir);
  EXPECT_EQ(other.exit_code, 2) << Describe(other);
  EXPECT_EQ(std::count(other.err.begin(), other.err.end(), '\n'), 1) << Describe(other);
  EXPECT_THAT(other.err, HasSubstr("--resume " + out));
  EXPECT_EQ(ReadFile(fs::path(out) / "gains.json"), gains);
  EXPECT_EQ(ReadFile(fs::path(out) / "history.jsonl"), history);
}

// ----------------------------------------------------------------------------------------
// Scenario sets.

std::vector<Scenario> Generated(long seed) {
  nlohmann::json document = LoadJsonFile(kSampled);
  document["scenario_set"] = {{"generate",
                               {{"count", 16},
                                {"seed", seed},
                                {"initial_q", {{"min", {0.8, -0.2}}, {"max", {1.2, 0.2}}}},
                                {"payload_mass", {{"min", 0.0}, {"max", 0.5}}},
                                {"fault_onset_shift", {{"min", -2.0}, {"max", 2.0}}}}}};
  return ParseConfig(document).scenarios;
}

TEST(ScenarioSet, GeneratedSetIsSeededAndInsideItsRanges) {
  const std::vector<Scenario> a = Generated(7), b = Generated(7), c = Generated(8);
  ASSERT_EQ(a.size(), 16u);
  ASSERT_EQ(b.size(), 16u);
  ASSERT_EQ(c.size(), 16u);
  int same_as_other_seed = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(ScenarioToJson(a[k]), ScenarioToJson(b[k])) << k;
    same_as_other_seed += ScenarioToJson(a[k]) == ScenarioToJson(c[k]);
    for (const Scenario& s : {a[k], c[k]}) {
      ASSERT_EQ(s.initial_q.size(), 2);
      EXPECT_GE(s.initial_q[0], 0.8);
      EXPECT_LE(s.initial_q[0], 1.2);
      EXPECT_GE(s.initial_q[1], -0.2);
      EXPECT_LE(s.initial_q[1], 0.2);
      EXPECT_GE(s.plant.payload_mass, 0.0);
      EXPECT_LE(s.plant.payload_mass, 0.5);
      ASSERT_EQ(s.faults.faults().size(), 2u);
      EXPECT_GE(s.faults.faults()[0].onset, 8.0);
      EXPECT_LE(s.faults.faults()[0].onset, 12.0);
      EXPECT_GE(s.faults.faults()[1].onset, 10.0);
      EXPECT_LE(s.faults.faults()[1].onset, 14.0);
      // What the generator does not vary stays the base scenario's.
      EXPECT_EQ(s.duration, 20.0);
      EXPECT_EQ(s.mode, SimulationMode::kSampled);
      EXPECT_EQ(s.faults.faults()[1].effectiveness, 0.15);
    }
  }
  EXPECT_EQ(same_as_other_seed, 0);
  // The sixteen are distinct from one another.
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = i + 1; j < a.size(); ++j) EXPECT_NE(a[i].initial_q, a[j].initial_q) << i << ", " << j;
  }
}

}  // namespace
}  // namespace tstune
