// The tuning cost over a scenario set: the Problem (tstune/optim/problem.h) the tuner
// minimises, over the box of a ParameterSpace. For gains theta and each scenario s, with b the baseline gains:
//   J_s = w_iae IAE_s/IAE_s(b) + w_spread spread_s/max(spread_s(b), floor)
//       + w_effort effort_s/effort_s(b) + w_tv TV_s/TV_s(b) + w_fault postfault_s/postfault_s(b)
// aggregated over s by mean or worst case. Weights are dimensionless. A run that diverges
// costs failure_penalty * (2 - t_fail / T): finite, and larger the earlier it failed; a
// joint that never converges makes its spread term nonconvergence_penalty. No NaN leaves.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tstune/control/controller.h"
#include "tstune/model/arm_model.h"
#include "tstune/optim/problem.h"
#include "tstune/parallel/job_dispatcher.h"
#include "tstune/sim/metrics.h"
#include "tstune/sim/scenario.h"
#include "tstune/tuning/parameter_space.h"

namespace tstune {

constexpr int kNumCostTerms = 5;
// Term names in residual order: iae, sync_spread, torque_effort, torque_tv, post_fault_error.
const std::array<const char*, kNumCostTerms>& CostTermNames();

enum class CostAggregate { kMean, kWorst };
const char* CostAggregateToString(CostAggregate aggregate);
bool StringToCostAggregate(const std::string& name, CostAggregate* aggregate);

struct CostOptions {
  std::array<double, kNumCostTerms> weights{1.0, 1.0, 0.1, 0.1, 0.0};
  CostAggregate aggregate = CostAggregate::kMean;
  double spread_floor = 0.01;             // [s] the spread normaliser is at least this
  double failure_penalty = 1000.0;        // cost of a scenario that diverges at t = T
  double nonconvergence_penalty = 100.0;  // normalised spread of a joint that never converges
  // Whose metrics normalise the terms and the relative torque limit (b above): another
  // law's gains, so that several laws are tuned on one cost (compare-laws); nothing: the
  // baseline gains'.
  std::optional<Gains> normalizer;
};

// Limits of the optional hard constraints; a value <= 0 is "not set".
struct CostConstraints {
  double settling_bound_max = 0.0;        // T1 + T2 <= this [s]
  double torque_peak_max = 0.0;           // max_s max_i |tau_i| <= this [N m]
  double torque_peak_max_relative = 0.0;  // max_s peak_s / peak_s(baseline) <= this
  double sync_spread_max = 0.0;           // max_s spread_s <= this [s]
  int count() const;
};

// One evaluation of the cost at a point z.
struct CostEvaluation {
  double cost = 0.0;                                              // aggregated, finite
  std::array<double, kNumCostTerms> terms{};                      // normalised terms, mean over scenarios
  std::vector<std::array<double, kNumCostTerms>> scenario_terms;  // weighted, per scenario
  std::vector<double> scenario_costs;                             // J_s (failures: the penalty)
  std::vector<double> constraints;                                // g_i <= 0 is satisfied, one per set constraint
  // The local stage's smooth stand-ins (docs/history/tuner-log.md#smooth-residuals-for-the-local-stage): the weighted
  // terms per scenario with the spread and the post-fault error from SmoothMetrics, and
  // the constraints with soft peaks (p-norms over samples, joints and scenarios) for the
  // maxima. Empty in records of builds before them.
  std::vector<std::array<double, kNumCostTerms>> smooth_scenario_terms;
  std::vector<double> smooth_constraints;
  int failures = 0;      // scenarios that diverged
  int nonconverged = 0;  // scenarios with a joint that never converged
  bool feasible() const;
  double violation() const;  // sum of max(0, g_i)
};

// The cost evaluation an Evaluation of TuningCost carries in its detail.
const CostEvaluation& CostDetail(const Evaluation& evaluation);

class TuningCost final : public Problem {
 public:
  // Runs the baseline gains (base.gains) on every scenario to get the normalisers. Every
  // batch of simulations goes to `dispatcher` when given (it must outlive the cost; an
  // MPI run's), else to `threads` threads here (the threads of each call); `engine` runs
  // them (tstune/sim/simulation_engine.h).
  TuningCost(std::shared_ptr<const ArmModel> arm, ControllerSettings base, std::vector<Scenario> scenarios,
             MetricOptions metrics, CostOptions options, CostConstraints constraints, ParameterSpace space, int threads,
             const JobDispatcher* dispatcher = nullptr, SimulationEngine engine = SimulationEngine::kScalar);

  // The Problem: the box of the space, starting at the baseline gains (clamped into it).
  Eigen::VectorXd LowerBounds() const override { return space_.LowerBounds(); }
  Eigen::VectorXd UpperBounds() const override { return space_.UpperBounds(); }
  Eigen::VectorXd StartPoint() const override { return space_.FromGains(space_.base()); }
  int num_constraints() const override { return constraints_.count(); }
  // One residual per scenario and term for the mean, one in all for the worst case.
  int num_residuals() const override;
  bool has_smooth_residuals() const override { return true; }
  // EvaluateCosts, each with its residuals, the CostEvaluation in its detail.
  std::vector<Evaluation> EvaluateBatch(const std::vector<Eigen::VectorXd>& points, int threads) const override;
  // A history record's fields: gains, cost, terms, constraints, failures, nonconverged,
  // scenario_costs, scenario_terms; and back.
  RecordFields Describe(const Eigen::VectorXd& z, const Evaluation& evaluation) const override;
  Evaluation Restore(const RecordFields& record) const override;
  // The same cost with every scenario integrated at one RK4 step per controller sample,
  // normalised by this cost's baseline, when every scenario is sampled with at least
  // kScreeningMinStepsPerSample steps per sample (ScreeningScenarios); nullptr otherwise.
  // Its evaluations count ScreeningCostRatio(the scenarios' fewest steps per sample) of
  // one (docs/tuner.md, "The screening stage").
  std::unique_ptr<Problem> Screening(double* cost_ratio) const override;
  static constexpr int kScreeningMinStepsPerSample = 8;
  // What a simulation at one RK4 step per controller sample costs, in simulations of the
  // same scenario at `steps_per_sample` steps: a part per sample (controller, observer,
  // nominal dynamics, record) and one per step, a step kScreeningStepCost of the sample's
  // part: 1.8 / (1 + 0.8 k) for k steps per sample, fitted to measured wall times
  // (docs/tuner.md, "The screening stage"). An arm whose steps cost more (a URDF chain)
  // has a lower true ratio.
  static double ScreeningCostRatio(long steps_per_sample);
  static constexpr double kScreeningStepCost = 0.8;
  // The screening scenarios: each scenario at dt = its sample period; empty when not every
  // scenario is sampled with kScreeningMinStepsPerSample steps per sample or more.
  static std::vector<Scenario> ScreeningScenarios(const std::vector<Scenario>& scenarios);
  // What a TuningCost simulates, in its job indices: a case per scenario, then a case per
  // screening scenario. An MPI run's workers must hold these.
  static std::vector<SimulationCase> Cases(const std::shared_ptr<const ArmModel>& arm, const ControllerSettings& base,
                                           const std::vector<Scenario>& scenarios, const MetricOptions& metrics,
                                           SimulationEngine engine = SimulationEngine::kScalar);

  const ParameterSpace& space() const { return space_; }
  const std::vector<Scenario>& scenarios() const { return scenarios_; }
  const std::vector<Metrics>& baseline() const { return baseline_; }
  // What normalises the terms: the normalizer's metrics (CostOptions::normalizer), else the baseline's.
  const std::vector<Metrics>& normalizers() const { return normalizers_; }
  const CostConstraints& constraints() const { return constraints_; }
  void Residuals(const CostEvaluation& evaluation, double* residuals) const;
  // The same from the smooth terms (a soft peak of the scenario costs for the worst case).
  void SmoothResiduals(const CostEvaluation& evaluation, double* residuals) const;
  // The Evaluation of a cost evaluation: its cost, constraints and residuals, and itself as detail.
  Evaluation ToEvaluation(CostEvaluation evaluation) const;

  // Simulations of all (point, scenario) pairs in one batch (see the constructor).
  std::vector<CostEvaluation> EvaluateCosts(const std::vector<Eigen::VectorXd>& points, int threads) const;
  CostEvaluation Evaluate(const Eigen::VectorXd& z, int threads) const;
  // Metrics of gains on every scenario.
  std::vector<Metrics> MetricsFor(const Gains& gains, int threads) const;

 private:
  // The screening cost of `full`: its screening cases, its normalisers.
  struct ScreeningOf {
    const TuningCost& full;
  };
  explicit TuningCost(ScreeningOf of);
  // Jobs index this cost's scenarios; they run on the cases of the whole set.
  std::vector<Metrics> RunJobs(std::vector<SimulationJob> jobs, int threads) const;
  CostEvaluation Combine(const Gains& gains, const std::vector<Metrics>& metrics) const;
  // Fills e->smooth_scenario_terms and e->smooth_constraints from Combine's exact ones
  // (failed: the scenarios Combine gave the failure penalty).
  void CombineSmooth(const Gains& gains, const std::vector<Metrics>& metrics, const std::vector<bool>& failed,
                     CostEvaluation* e) const;

  // Cases(...), shared with the screening cost, and the case of each scenario of this cost.
  std::shared_ptr<const std::vector<SimulationCase>> cases_;
  std::vector<int> case_of_scenario_;
  std::vector<Scenario> scenarios_;
  CostOptions options_;
  CostConstraints constraints_;
  ParameterSpace space_;
  const JobDispatcher* dispatcher_;
  std::vector<Metrics> baseline_;     // the baseline gains' metrics, per scenario
  std::vector<Metrics> normalizers_;  // the normalizer's (CostOptions::normalizer), or the baseline's
  double smooth_peak_order_;          // p of the p-norms over joints and scenarios (MetricOptions::smooth)
};

}  // namespace tstune
