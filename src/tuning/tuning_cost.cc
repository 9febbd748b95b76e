#include "tstune/tuning/tuning_cost.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "tstune/enum_names.h"
#include "tstune/errors.h"

namespace tstune {

const std::array<const char*, kNumCostTerms>& CostTermNames() {
  static const std::array<const char*, kNumCostTerms> names = {"iae", "sync_spread", "torque_effort", "torque_tv",
                                                               "post_fault_error"};
  return names;
}

namespace {
constexpr EnumName<CostAggregate> kAggregateNames[] = {{CostAggregate::kMean, "mean"},
                                                       {CostAggregate::kWorst, "worst"}};

// T1 + T2 [s] of the laws that have the paper's surface; the config refuses the constraint
// for the others (tuning_config.h), so 0 here is never compared with a limit.
double SettlingBoundTotal(const Gains& gains) {
  return HasSurfaceGains(gains.law()) ? ComputeSettlingBounds(gains.surface()).total() : 0.0;
}
}  // namespace

const char* CostAggregateToString(CostAggregate aggregate) { return NameOf(kAggregateNames, aggregate); }

bool StringToCostAggregate(const std::string& name, CostAggregate* aggregate) {
  return ValueInto(kAggregateNames, name, aggregate);
}

int CostConstraints::count() const {
  return (settling_bound_max > 0) + (torque_peak_max > 0) + (torque_peak_max_relative > 0) + (sync_spread_max > 0);
}

bool CostEvaluation::feasible() const { return violation() == 0.0; }

double CostEvaluation::violation() const {
  double v = 0.0;
  for (double g : constraints) v += std::max(0.0, g);
  return v;
}

TuningCost::TuningCost(std::shared_ptr<const ArmModel> arm, ControllerSettings base, std::vector<Scenario> scenarios,
                       MetricOptions metrics, CostOptions options, CostConstraints constraints, ParameterSpace space,
                       int threads, const JobDispatcher* dispatcher, SimulationEngine engine)
    : cases_(std::make_shared<const std::vector<SimulationCase>>(Cases(arm, base, scenarios, metrics, engine))),
      scenarios_(std::move(scenarios)),
      options_(options),
      constraints_(constraints),
      space_(std::move(space)),
      dispatcher_(dispatcher),
      smooth_peak_order_(metrics.smooth.peak_order) {
  case_of_scenario_.resize(scenarios_.size());
  std::iota(case_of_scenario_.begin(), case_of_scenario_.end(), 0);
  baseline_ = MetricsFor(base.gains, threads);
  normalizers_ = options_.normalizer ? MetricsFor(*options_.normalizer, threads) : baseline_;
}

std::vector<Scenario> TuningCost::ScreeningScenarios(const std::vector<Scenario>& scenarios) {
  std::vector<Scenario> coarse;
  for (const Scenario& s : scenarios) {
    if (s.mode != SimulationMode::kSampled || s.StepsPerSample() < kScreeningMinStepsPerSample) return {};
    coarse.push_back(s);
    coarse.back().dt = s.sample_period();
  }
  return coarse;
}

std::vector<SimulationCase> TuningCost::Cases(const std::shared_ptr<const ArmModel>& arm,
                                              const ControllerSettings& base, const std::vector<Scenario>& scenarios,
                                              const MetricOptions& metrics, SimulationEngine engine) {
  std::vector<SimulationCase> cases = MakeCases(arm, base, scenarios, metrics, engine);
  const std::vector<SimulationCase> coarse = MakeCases(arm, base, ScreeningScenarios(scenarios), metrics, engine);
  cases.insert(cases.end(), coarse.begin(), coarse.end());
  return cases;
}

TuningCost::TuningCost(ScreeningOf of)
    : cases_(of.full.cases_),
      options_(of.full.options_),
      constraints_(of.full.constraints_),
      space_(of.full.space_),
      dispatcher_(of.full.dispatcher_),
      baseline_(of.full.baseline_),
      normalizers_(of.full.normalizers_),
      smooth_peak_order_(of.full.smooth_peak_order_) {
  const int n = static_cast<int>(of.full.scenarios_.size());
  for (int s = 0; s < n; ++s) {
    case_of_scenario_.push_back(n + s);
    scenarios_.push_back((*cases_)[n + s].scenario);
  }
}

std::unique_ptr<Problem> TuningCost::Screening(double* cost_ratio) const {
  // Only the problem itself has one (its scenarios are the first cases), and only when
  // Cases made screening cases.
  if (case_of_scenario_.empty() || case_of_scenario_.front() != 0 || cases_->size() != 2 * scenarios_.size()) {
    return nullptr;
  }
  long fewest = std::numeric_limits<long>::max();  // steps per sample: the dearest ratio
  for (const Scenario& s : scenarios_) fewest = std::min(fewest, s.StepsPerSample());
  *cost_ratio = ScreeningCostRatio(fewest);
  return std::unique_ptr<Problem>(new TuningCost(ScreeningOf{*this}));
}

double TuningCost::ScreeningCostRatio(long steps_per_sample) {
  return (1.0 + kScreeningStepCost) / (1.0 + kScreeningStepCost * static_cast<double>(steps_per_sample));
}

std::vector<Metrics> TuningCost::RunJobs(std::vector<SimulationJob> jobs, int threads) const {
  for (SimulationJob& job : jobs) job.case_index = case_of_scenario_[job.case_index];
  if (dispatcher_) return dispatcher_->Run(jobs, *cases_);
  return ThreadDispatcher(threads).Run(jobs, *cases_);
}

std::vector<Metrics> TuningCost::MetricsFor(const Gains& gains, int threads) const {
  std::vector<SimulationJob> jobs;
  for (int s = 0; s < static_cast<int>(scenarios_.size()); ++s) jobs.push_back({s, gains});
  return RunJobs(std::move(jobs), threads);
}

namespace {

// value / reference, with a reference that is never 0. A baseline that gave no finite
// reference (its run failed before the fault, or never converged) normalises by the floor.
double Ratio(double value, double reference, double floor) {
  if (!std::isfinite(reference)) reference = floor;
  return value / std::max(reference, floor);
}

}  // namespace

// Longer than most (about 60 lines): one pass over the scenarios that normalises, weights
// and aggregates the five terms and the constraints together; split, each part would walk
// the scenarios again with the same indices.
CostEvaluation TuningCost::Combine(const Gains& gains, const std::vector<Metrics>& metrics) const {
  const int count = static_cast<int>(scenarios_.size());
  CostEvaluation e;
  e.scenario_terms.assign(count, {});
  e.scenario_costs.assign(count, 0.0);
  double worst_peak = 0.0, worst_peak_ratio = 0.0, worst_spread = 0.0;
  std::vector<bool> failed_scenarios(count, false);
  for (int s = 0; s < count; ++s) {
    const Metrics& m = metrics[s];
    const Metrics& b = normalizers_[s];
    const double duration = scenarios_[s].duration;
    std::array<double, kNumCostTerms> normalised{};
    normalised[0] = Ratio(m.TotalIae(), b.TotalIae(), 1e-12);
    if (std::isinf(m.sync_spread)) {
      normalised[1] = options_.nonconvergence_penalty;
      ++e.nonconverged;
    } else {
      normalised[1] = Ratio(m.sync_spread, b.sync_spread, options_.spread_floor);
    }
    normalised[2] = Ratio(m.torque_effort, b.torque_effort, 1e-12);
    normalised[3] = Ratio(m.torque_tv.sum(), b.torque_tv.sum(), 1e-12);
    normalised[4] =
        std::isnan(m.post_fault_max_error) ? 0.0 : Ratio(m.post_fault_max_error, b.post_fault_max_error, 1e-12);
    double cost = 0.0;
    for (int k = 0; k < kNumCostTerms; ++k) {
      // A term that does not count must not carry a NaN in: 0 * NaN is NaN.
      e.scenario_terms[s][k] = options_.weights[k] == 0.0 ? 0.0 : options_.weights[k] * normalised[k];
      cost += e.scenario_terms[s][k];
    }
    const bool failed = m.status != SimulationStatus::kCompleted || !std::isfinite(cost);
    if (failed) {
      // Graded: a run that fails late is better than one that fails at once.
      const double fraction = std::isfinite(m.failure_time) ? std::clamp(m.failure_time / duration, 0.0, 1.0) : 0.0;
      cost = options_.failure_penalty * (2.0 - fraction);
      e.scenario_terms[s].fill(0.0);
      e.scenario_terms[s][0] = cost;
      normalised.fill(0.0);
      ++e.failures;
      failed_scenarios[s] = true;
    }
    e.scenario_costs[s] = cost;
    for (int k = 0; k < kNumCostTerms; ++k) e.terms[k] += normalised[k] / count;
    const double peak = failed ? 1e6 : m.torque_peak.maxCoeff();
    worst_peak = std::max(worst_peak, peak);
    worst_peak_ratio = std::max(worst_peak_ratio, peak / std::max(b.torque_peak.maxCoeff(), 1e-12));
    worst_spread = std::max(worst_spread, failed || std::isinf(m.sync_spread) ? 1e6 : m.sync_spread);
  }
  if (options_.aggregate == CostAggregate::kMean) {
    for (double c : e.scenario_costs) e.cost += c / count;
  } else {
    e.cost = *std::max_element(e.scenario_costs.begin(), e.scenario_costs.end());
  }
  // Constraints, normalised: g = value / limit - 1 <= 0.
  auto add = [&](double limit, double value) {
    if (limit > 0.0) e.constraints.push_back(std::min(value / limit - 1.0, 1e6));
  };
  add(constraints_.settling_bound_max, SettlingBoundTotal(gains));
  add(constraints_.torque_peak_max, worst_peak);
  add(constraints_.torque_peak_max_relative, worst_peak_ratio);
  add(constraints_.sync_spread_max, worst_spread);
  CombineSmooth(gains, metrics, failed_scenarios, &e);
  return e;
}

// Combine's terms and constraints with the smooth metrics in place of the exact ones
// where those are not smooth: the spread and the post-fault error, normalised by the same
// baseline values; the maxima over joints and scenarios as p-norms. A failed scenario
// keeps Combine's penalty (no smooth stand-in exists for a run that did not finish).
void TuningCost::CombineSmooth(const Gains& gains, const std::vector<Metrics>& metrics, const std::vector<bool>& failed,
                               CostEvaluation* e) const {
  const int count = static_cast<int>(scenarios_.size());
  const double p = smooth_peak_order_;
  e->smooth_scenario_terms = e->scenario_terms;
  Eigen::ArrayXd peak(count), peak_ratio(count), spread(count);
  for (int s = 0; s < count; ++s) {
    const SmoothMetrics& m = metrics[s].smooth;
    const Metrics& b = normalizers_[s];
    std::array<double, kNumCostTerms>& terms = e->smooth_scenario_terms[s];
    if (!failed[s]) {
      const double spread_term = std::isinf(m.sync_spread) ? options_.nonconvergence_penalty
                                                           : Ratio(m.sync_spread, b.sync_spread, options_.spread_floor);
      const double fault_term =
          std::isnan(m.post_fault_max_error) ? 0.0 : Ratio(m.post_fault_max_error, b.post_fault_max_error, 1e-12);
      if (options_.weights[1] != 0.0) terms[1] = options_.weights[1] * spread_term;
      if (options_.weights[4] != 0.0) terms[4] = options_.weights[4] * fault_term;
    }
    peak[s] = failed[s] ? 1e6 : SoftPeak(m.torque_peak.array(), p);
    peak_ratio[s] = peak[s] / std::max(b.torque_peak.maxCoeff(), 1e-12);
    spread[s] = failed[s] || std::isinf(m.sync_spread) ? 1e6 : m.sync_spread;
  }
  e->smooth_constraints.clear();
  auto add = [&](double limit, double value) {
    if (limit > 0.0) e->smooth_constraints.push_back(std::min(value / limit - 1.0, 1e6));
  };
  add(constraints_.settling_bound_max, SettlingBoundTotal(gains));
  add(constraints_.torque_peak_max, SoftPeak(peak, p));
  add(constraints_.torque_peak_max_relative, SoftPeak(peak_ratio, p));
  add(constraints_.sync_spread_max, SoftPeak(spread, p));
}

std::vector<CostEvaluation> TuningCost::EvaluateCosts(const std::vector<Eigen::VectorXd>& points, int threads) const {
  const int count = static_cast<int>(scenarios_.size());
  std::vector<Gains> gains(points.size());
  for (size_t p = 0; p < points.size(); ++p) gains[p] = space_.ToGains(points[p]);
  // One flat batch of (point, scenario) jobs: every thread works even for one scenario.
  std::vector<SimulationJob> jobs;
  jobs.reserve(points.size() * count);
  for (size_t p = 0; p < points.size(); ++p) {
    for (int s = 0; s < count; ++s) jobs.push_back({s, gains[p]});
  }
  const std::vector<Metrics> metrics = RunJobs(jobs, threads);
  std::vector<CostEvaluation> out;
  out.reserve(points.size());
  for (size_t p = 0; p < points.size(); ++p) {
    out.push_back(
        Combine(gains[p], std::vector<Metrics>(metrics.begin() + p * count, metrics.begin() + (p + 1) * count)));
  }
  return out;
}

CostEvaluation TuningCost::Evaluate(const Eigen::VectorXd& z, int threads) const {
  return EvaluateCosts({z}, threads).front();
}

Evaluation TuningCost::ToEvaluation(CostEvaluation cost) const {
  Evaluation e;
  e.cost = cost.cost;
  e.constraints = cost.constraints;
  e.residuals.resize(num_residuals());
  Residuals(cost, e.residuals.data());
  if (!cost.smooth_scenario_terms.empty()) {
    e.smooth_residuals.resize(num_residuals());
    SmoothResiduals(cost, e.smooth_residuals.data());
    e.smooth_constraints = cost.smooth_constraints;
  }
  e.detail = std::move(cost);
  return e;
}

std::vector<Evaluation> TuningCost::EvaluateBatch(const std::vector<Eigen::VectorXd>& points, int threads) const {
  std::vector<Evaluation> out;
  out.reserve(points.size());
  for (CostEvaluation& cost : EvaluateCosts(points, threads)) out.push_back(ToEvaluation(std::move(cost)));
  return out;
}

const CostEvaluation& CostDetail(const Evaluation& evaluation) {
  return std::any_cast<const CostEvaluation&>(evaluation.detail);
}

namespace {

std::vector<RecordFields::Row> TermsTable(const std::vector<std::array<double, kNumCostTerms>>& rows) {
  std::vector<RecordFields::Row> table;
  table.reserve(rows.size());
  for (const auto& row : rows) table.emplace_back(row.begin(), row.end());
  return table;
}

std::vector<std::array<double, kNumCostTerms>> TermsRows(const RecordFields& record, const std::string& name) {
  std::vector<std::array<double, kNumCostTerms>> rows;
  for (const RecordFields::Row& row : record.Table(name)) {
    if (row.size() != kNumCostTerms) {
      throw RecordError("field \"" + name + "\" has rows of " + std::to_string(row.size()) + " terms, not " +
                        std::to_string(kNumCostTerms));
    }
    std::array<double, kNumCostTerms> terms{};
    std::copy(row.begin(), row.end(), terms.begin());
    rows.push_back(terms);
  }
  return rows;
}

}  // namespace

RecordFields TuningCost::Describe(const Eigen::VectorXd& z, const Evaluation& evaluation) const {
  const CostEvaluation& e = CostDetail(evaluation);
  RecordFields record;
  const Gains gains = space_.ToGains(z);
  for (int i = 0; i < gains.size(); ++i) record.groups["gains"][gains.name(i)] = gains.value(i);
  for (int k = 0; k < kNumCostTerms; ++k) record.groups["terms"][CostTermNames()[k]] = e.terms[k];
  record.numbers["cost"] = e.cost;
  record.lists["constraints"] = e.constraints;
  record.integers["failures"] = e.failures;
  record.integers["nonconverged"] = e.nonconverged;
  record.lists["scenario_costs"] = e.scenario_costs;
  record.tables["scenario_terms"] = TermsTable(e.scenario_terms);
  if (!e.smooth_scenario_terms.empty()) {
    record.tables["smooth_scenario_terms"] = TermsTable(e.smooth_scenario_terms);
    record.lists["smooth_constraints"] = e.smooth_constraints;
  }
  return record;
}

Evaluation TuningCost::Restore(const RecordFields& record) const {
  CostEvaluation e;
  e.cost = record.Number("cost");
  const RecordFields::Group& terms = record.GroupOf("terms");
  for (int k = 0; k < kNumCostTerms; ++k) {
    const auto term = terms.find(CostTermNames()[k]);
    if (term == terms.end()) throw RecordError(std::string("field \"terms\" has no \"") + CostTermNames()[k] + "\"");
    e.terms[k] = term->second;
  }
  e.constraints = record.List("constraints");
  e.failures = static_cast<int>(record.Integer("failures"));
  e.nonconverged = static_cast<int>(record.Integer("nonconverged"));
  e.scenario_costs = record.List("scenario_costs");
  e.scenario_terms = TermsRows(record, "scenario_terms");
  if (record.Has("smooth_scenario_terms")) {
    e.smooth_scenario_terms = TermsRows(record, "smooth_scenario_terms");
    e.smooth_constraints = record.List("smooth_constraints");
    if (e.smooth_scenario_terms.size() != scenarios_.size() || e.smooth_constraints.size() != e.constraints.size()) {
      throw HistoryMismatch("its smooth terms are not of this config's scenarios and constraints");
    }
  }
  if (e.scenario_terms.size() != scenarios_.size()) {
    // Residuals would read past them: the record is of another scenario set.
    throw HistoryMismatch("it has " + std::to_string(e.scenario_terms.size()) + " scenarios; this config has " +
                          std::to_string(scenarios_.size()));
  }
  return ToEvaluation(std::move(e));
}

int TuningCost::num_residuals() const {
  return options_.aggregate == CostAggregate::kMean ? static_cast<int>(scenarios_.size()) * kNumCostTerms : 1;
}

namespace {

// One residual per scenario and term, sqrt(2 term / scenarios): 0.5 |r|^2 is the mean cost.
void MeanResiduals(const std::vector<std::array<double, kNumCostTerms>>& scenario_terms, double* r) {
  const double count = static_cast<double>(scenario_terms.size());
  for (size_t s = 0; s < scenario_terms.size(); ++s) {
    for (int k = 0; k < kNumCostTerms; ++k) {
      r[s * kNumCostTerms + k] = std::sqrt(2.0 * std::max(0.0, scenario_terms[s][k]) / count);
    }
  }
}

}  // namespace

void TuningCost::Residuals(const CostEvaluation& e, double* r) const {
  if (options_.aggregate == CostAggregate::kWorst) {
    r[0] = std::sqrt(2.0 * e.cost);
    return;
  }
  MeanResiduals(e.scenario_terms, r);
}

void TuningCost::SmoothResiduals(const CostEvaluation& e, double* r) const {
  if (options_.aggregate == CostAggregate::kWorst) {
    Eigen::ArrayXd costs = Eigen::ArrayXd::Zero(static_cast<Eigen::Index>(scenarios_.size()));
    for (size_t s = 0; s < scenarios_.size(); ++s) {
      for (double term : e.smooth_scenario_terms[s]) costs[static_cast<Eigen::Index>(s)] += term;
    }
    r[0] = std::sqrt(2.0 * SoftPeak(costs, smooth_peak_order_));
    return;
  }
  MeanResiduals(e.smooth_scenario_terms, r);
}

}  // namespace tstune
