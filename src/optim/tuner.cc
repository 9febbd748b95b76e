#include "tstune/optim/tuner.h"

#include <nlopt.h>

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "tstune/control/gains.h"
#include "tstune/errors.h"

namespace tstune {

bool IsBetter(const CostEvaluation& a, const CostEvaluation& b) {
  if (a.feasible() != b.feasible()) return a.feasible();
  if (!a.feasible()) return a.violation() < b.violation();
  return a.cost < b.cost;
}

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Evaluates points under history keys: answers recorded ones from the log, simulates the
// rest (in parallel), records them, and reports progress.
class Evaluator {
 public:
  Evaluator(const TuningProblem& cost, const TunerOptions& options) : cost_(cost), options_(options) {}

  std::vector<CostEvaluation> Run(const std::string& stage, int island, long first_index,
                                  const std::vector<Eigen::VectorXd>& points, int threads,
                                  StageSummary* summary) {
    std::vector<CostEvaluation> out(points.size());
    std::vector<Eigen::VectorXd> missing;
    std::vector<size_t> missing_at;
    for (size_t p = 0; p < points.size(); ++p) {
      const EvaluationKey key{stage, island, first_index + static_cast<long>(p)};
      const EvaluationRecord* record = options_.log ? options_.log->Find(key) : nullptr;
      if (record) {
        if (record->z.size() != points[p].size() ||
            (record->z - points[p]).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + points[p].cwiseAbs().maxCoeff())) {
          throw ConfigError("--resume: the history does not match this config (evaluation " + stage +
                            "/" + std::to_string(island) + "/" + std::to_string(key.index) +
                            " was at another point); resume with the run's own config.json, and a build whose search "
                            "is the same (summary.json names the build that wrote the run)");
        }
        if (static_cast<int>(record->evaluation.constraints.size()) != cost_.num_constraints()) {
          throw ConfigError("--resume: evaluation " + stage + "/" + std::to_string(island) + "/" +
                            std::to_string(key.index) + " of the history has " +
                            std::to_string(record->evaluation.constraints.size()) +
                            " constraint values; this config has " + std::to_string(cost_.num_constraints()));
        }
        out[p] = record->evaluation;
        std::lock_guard<std::mutex> lock(mutex_);
        ++summary->replayed;
      } else {
        missing.push_back(points[p]);
        missing_at.push_back(p);
      }
    }
    if (!missing.empty()) {
      std::vector<CostEvaluation> fresh = cost_.EvaluateBatch(missing, threads);
      for (size_t m = 0; m < missing.size(); ++m) {
        const size_t p = missing_at[m];
        out[p] = fresh[m];
        if (options_.log) {
          EvaluationRecord record{{stage, island, first_index + static_cast<long>(p)}, points[p],
                                  GainsToJson(cost_.space().ToGains(points[p])), fresh[m], StageElapsed()};
          options_.log->Append(record);
        }
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    summary->evaluations += static_cast<long>(points.size());
    for (const CostEvaluation& e : out) {
      if (!has_best_ || IsBetter(e, best_)) {
        best_ = e;
        has_best_ = true;
      }
    }
    summary->best_cost = best_.cost;
    if (options_.progress) {
      TunerProgress progress{stage, summary->evaluations, budget_, best_.cost, StageElapsedLocked()};
      options_.progress(progress);
    }
    return out;
  }

  // Starts counting a new stage for progress reports. A resumed stage's clock goes on
  // from the largest elapsed time on record for it (all islands' records, replayed or not
  // yet), so that fresh records never get a smaller one.
  void BeginStage(const std::string& stage, long budget) {
    const double on_record = options_.log ? options_.log->LargestElapsed(stage) : 0.0;
    std::lock_guard<std::mutex> lock(mutex_);
    budget_ = budget;
    has_best_ = false;
    stage_start_ = Clock::now();
    replayed_elapsed_ = on_record;
  }

  // The stage's wall time [s] so far: what the replayed records took when they were
  // evaluated, plus this session's time.
  double StageElapsed() {
    std::lock_guard<std::mutex> lock(mutex_);
    return StageElapsedLocked();
  }

 private:
  const TuningProblem& cost_;
  const TunerOptions& options_;
  std::mutex mutex_;
  CostEvaluation best_;
  bool has_best_ = false;
  long budget_ = 0;
  Clock::time_point stage_start_ = Clock::now();
  double replayed_elapsed_ = 0.0;  // the largest elapsed time on record for this stage

  double StageElapsedLocked() const { return replayed_elapsed_ + Seconds(stage_start_); }
};

// ----------------------------------------------------------------------------------------
// Global stage: one NLopt search per island.

struct Island {
  int index = 0;
  int threads = 1;
  long count = 0;
  Evaluator* evaluator = nullptr;
  StageSummary* summary = nullptr;
  const std::atomic<bool>* interrupt = nullptr;
  nlopt_opt opt = nullptr;
  Eigen::VectorXd last_z, best_z;
  CostEvaluation last, best;
  bool has_last = false, has_best = false;
  std::exception_ptr error;
  nlopt_result result = NLOPT_FAILURE;
};

struct ConstraintCallback {
  Island* island;
  int index;
};

const CostEvaluation& EvaluateAt(Island* s, unsigned n, const double* x) {
  const Eigen::Map<const Eigen::VectorXd> z(x, n);
  if (s->has_last && s->last_z == z) return s->last;  // NLopt asks f and each g at one x
  s->last = s->evaluator->Run("global", s->index, s->count, {z}, s->threads, s->summary).front();
  ++s->count;
  s->last_z = z;
  s->has_last = true;
  if (!s->has_best || IsBetter(s->last, s->best)) {
    s->best = s->last;
    s->best_z = z;
    s->has_best = true;
  }
  return s->last;
}

// Exceptions must not cross NLopt (it would turn them into a bare "failure"): keep the
// first, stop the search, rethrow after nlopt_optimize.
double Objective(unsigned n, const double* x, double* /*gradient*/, void* data) {
  auto* s = static_cast<Island*>(data);
  try {
    if (s->interrupt && s->interrupt->load()) {
      nlopt_force_stop(s->opt);
      return HUGE_VAL;
    }
    return EvaluateAt(s, n, x).cost;
  } catch (...) {
    if (!s->error) s->error = std::current_exception();
    nlopt_force_stop(s->opt);
    return HUGE_VAL;
  }
}

double Constraint(unsigned n, const double* x, double* /*gradient*/, void* data) {
  auto* c = static_cast<ConstraintCallback*>(data);
  try {
    if (c->island->interrupt && c->island->interrupt->load()) {
      nlopt_force_stop(c->island->opt);
      return HUGE_VAL;
    }
    return EvaluateAt(c->island, n, x).constraints[c->index];
  } catch (...) {
    if (!c->island->error) c->island->error = std::current_exception();
    nlopt_force_stop(c->island->opt);
    return HUGE_VAL;
  }
}

std::string DescribeResult(nlopt_result r) {
  switch (r) {
    case NLOPT_MAXEVAL_REACHED: return "evaluation budget reached";
    case NLOPT_MAXTIME_REACHED: return "time limit reached";
    case NLOPT_FORCED_STOP: return "stopped";
    case NLOPT_STOPVAL_REACHED: return "target cost reached";
    case NLOPT_FTOL_REACHED: return "converged (cost tolerance)";
    case NLOPT_XTOL_REACHED: return "converged (parameter tolerance)";
    case NLOPT_SUCCESS: return "converged";
    default: return std::string("NLopt failure (") + nlopt_result_to_string(r) + ")";
  }
}

void RunIsland(const TuningSettings& settings, const TuningProblem& cost, const Eigen::VectorXd& z0,
               Island* s) {
  const int d = cost.dimension();
  int algorithm = NLOPT_GN_CRS2_LM;
  bool takes_constraints = false;
  if (settings.algorithm != "auto") LookUpAlgorithm(settings.algorithm, &algorithm, &takes_constraints);
  const int constraints = cost.num_constraints();
  const long per_island = settings.evaluations / settings.islands +
                          (s->index < settings.evaluations % settings.islands ? 1 : 0);
  const bool wrap = constraints > 0 && !takes_constraints;
  nlopt_opt inner = nullptr;
  if (wrap) {
    // AUGLAG around the chosen algorithm (always with a local optimizer: 2.7.1 crashes without).
    s->opt = nlopt_create(NLOPT_AUGLAG, d);
    inner = nlopt_create(static_cast<nlopt_algorithm>(algorithm), d);
    nlopt_set_ftol_rel(inner, 1e-6);
    // AUGLAG hands its inner optimizer what is left after x0, and NLopt reads a limit of 0
    // as none: bound the inner one itself.
    nlopt_set_maxeval(inner, static_cast<int>(per_island));
  } else {
    s->opt = nlopt_create(static_cast<nlopt_algorithm>(algorithm), d);
  }
  const Eigen::VectorXd lo = cost.space().LowerBounds(), hi = cost.space().UpperBounds();
  for (nlopt_opt o : {s->opt, inner}) {
    if (!o) continue;
    nlopt_set_lower_bounds(o, lo.data());
    nlopt_set_upper_bounds(o, hi.data());
  }
  if (inner) {
    nlopt_set_local_optimizer(s->opt, inner);
    nlopt_destroy(inner);  // set_local_optimizer copied it
  }
  nlopt_set_maxeval(s->opt, static_cast<int>(per_island));
  if (settings.time_limit > 0.0) nlopt_set_maxtime(s->opt, settings.time_limit);
  nlopt_set_min_objective(s->opt, Objective, s);
  std::vector<ConstraintCallback> callbacks(constraints);
  for (int c = 0; c < constraints; ++c) {
    callbacks[c] = {s, c};
    nlopt_add_inequality_constraint(s->opt, Constraint, &callbacks[c], 0.0);
  }
  // Island 0 starts from the baseline gains, the others from seeded random points.
  Eigen::VectorXd x = z0;
  std::mt19937_64 rng(settings.seed * 1000003ULL + static_cast<std::uint64_t>(s->index));
  if (s->index > 0) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < d; ++i) x[i] = lo[i] + (hi[i] - lo[i]) * unit(rng);
  }
  nlopt_srand(settings.seed * 7919ULL + static_cast<std::uint64_t>(s->index));  // thread-local in NLopt
  double f = 0.0;
  if (per_island <= 1) {
    // One evaluation: the start itself (AUGLAG would have nothing left to limit its inner search).
    Objective(static_cast<unsigned>(d), x.data(), nullptr, s);
    s->result = NLOPT_MAXEVAL_REACHED;
  } else {
    s->result = nlopt_optimize(s->opt, x.data(), &f);
  }
  nlopt_destroy(s->opt);
  s->opt = nullptr;
}

// ----------------------------------------------------------------------------------------
// Local stage: Ceres on residuals with 0.5 |r|^2 = cost, central differences in parallel.

// Constraints are g = value / limit - 1 <= 0, held at g <= -margin in the local stage so
// that iterates converging onto the limit from either side land feasible (1e-4 is 0.01 %
// of the limit).
constexpr double kConstraintMargin = 1e-4;

// The augmented Lagrangian of the local stage (Powell-Hestenes-Rockafellar, for
// inequalities): each constraint adds the residual sqrt(mu) max(0, g + margin + lambda/mu),
// i.e. (mu/2) max(0, g + margin + lambda/mu)^2 to the cost. Between Ceres solves the
// multipliers move, lambda <- max(0, lambda + mu (g + margin)), and mu grows tenfold when
// the violation did not shrink to a quarter. With lambda near its optimum, the constrained
// minimiser lies where the hinge is smooth and mu need not be steep, which a plain penalty
// cannot offer: along an active limit it made Levenberg-Marquardt crawl.
constexpr double kInitialPenalty = 100.0;
constexpr double kMaximumPenalty = 1e6;
constexpr int kIterationsPerRound = 5;  // Ceres iterations between multiplier updates
constexpr double kSmallestCarriedRadius = 1e-3;  // below it a round starts from Ceres's default

class LocalResiduals : public ceres::CostFunction {
 public:
  LocalResiduals(const TuningProblem& cost, Evaluator* evaluator, StageSummary* summary,
                 const TuningSettings& settings, int threads)
      : cost_(cost),
        evaluator_(evaluator),
        summary_(summary),
        threads_(threads),
        lo_(cost.space().LowerBounds()),
        hi_(cost.space().UpperBounds()),
        step_(settings.fd_step * (hi_ - lo_)),
        constraints_(cost.num_constraints()),
        multipliers_(Eigen::VectorXd::Zero(constraints_)) {
    set_num_residuals(cost.num_residuals() + constraints_);
    mutable_parameter_block_sizes()->push_back(cost.dimension());
  }

  // The augmented Lagrangian's multipliers (one per constraint, >= 0) and penalty mu > 0.
  void SetLagrangian(const Eigen::VectorXd& multipliers, double penalty) {
    multipliers_ = multipliers;
    penalty_ = penalty;
  }

  // First-order multiplier estimates at z: for each constraint within 5 % of its limit,
  // lambda = max(0, -grad g . grad f / |grad g|^2), from one central-difference sweep.
  // A first round with lambda = 0 would leave the limit out of the Gauss-Newton model
  // wherever the hinge is off, and Levenberg-Marquardt would waste its iterations on
  // steps across the limit that it then rejects.
  Eigen::VectorXd FirstOrderMultipliers(const Eigen::VectorXd& z_in) const {
    const int d = cost_.dimension();
    const int n = cost_.num_residuals();
    std::vector<Eigen::VectorXd> points;
    const std::vector<CostEvaluation> e = Sweep(z_in, /*probes=*/true, &points);
    Eigen::VectorXd r0(n), rp(n), rm(n), grad_f(d);
    Eigen::MatrixXd grad_g(constraints_, d);
    cost_.Residuals(e[0], r0.data());
    for (int i = 0; i < d; ++i) {
      const double h = points[1 + 2 * i][i] - points[2 + 2 * i][i];
      cost_.Residuals(e[1 + 2 * i], rp.data());
      cost_.Residuals(e[2 + 2 * i], rm.data());
      grad_f[i] = h > 0.0 ? r0.dot(rp - rm) / h : 0.0;  // d (|r|^2 / 2) / dz_i
      for (int c = 0; c < constraints_; ++c) {
        grad_g(c, i) = h > 0.0 ? (e[1 + 2 * i].constraints[c] - e[2 + 2 * i].constraints[c]) / h : 0.0;
      }
    }
    // min |grad f + G^T lambda| over lambda >= 0, by projected Gauss-Seidel on the normal
    // equations (a few constraints; parallel ones, such as two torque limits, share the
    // force instead of each taking all of it). Constraints far from their limit, or whose
    // gradient is lost in the difference noise, keep lambda = 0.
    std::vector<int> near;
    for (int c = 0; c < constraints_; ++c) {
      if (e[0].constraints[c] >= -0.05 && grad_g.row(c).norm() > 1e-8 && grad_g.row(c).allFinite()) near.push_back(c);
    }
    Eigen::VectorXd multipliers = Eigen::VectorXd::Zero(constraints_);
    if (near.empty() || !grad_f.allFinite()) return multipliers;
    const int k = static_cast<int>(near.size());
    Eigen::MatrixXd g(k, d);
    for (int a = 0; a < k; ++a) g.row(a) = grad_g.row(near[a]);
    const Eigen::MatrixXd normal = g * g.transpose();
    const Eigen::VectorXd rhs = -g * grad_f;
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(k);
    for (int sweep = 0; sweep < 100; ++sweep) {
      for (int a = 0; a < k; ++a) {
        const double off = normal.row(a).dot(lambda) - normal(a, a) * lambda[a];
        lambda[a] = std::max(0.0, (rhs[a] - off) / normal(a, a));
      }
    }
    // At most a 5 % shift of the hinge (lambda / mu): an estimate, not a certainty.
    for (int a = 0; a < k; ++a) multipliers[near[a]] = std::min(lambda[a], 0.05 * kInitialPenalty);
    return multipliers;
  }

  // The evaluation of a point evaluated as a residual centre (not as a finite-difference
  // probe), or nullptr.
  const CostEvaluation* Find(const Eigen::VectorXd& z) const {
    const Eigen::VectorXd clamped = z.cwiseMax(lo_).cwiseMin(hi_);
    for (auto it = centres_.rbegin(); it != centres_.rend(); ++it) {
      if (it->first == clamped) return &it->second;
    }
    return nullptr;
  }

  // Exceptions must not cross Ceres: keep the first, fail this evaluation, and let the
  // iteration callback abort; Tune rethrows it after Solve.
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (error_) return false;
    try {
      return EvaluateOrThrow(parameters, residuals, jacobians);
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  }

  std::exception_ptr error() const { return error_; }

  bool EvaluateOrThrow(double const* const* parameters, double* residuals, double** jacobians) const {
    const int d = cost_.dimension();
    const int m = num_residuals();
    const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(parameters[0], d);
    const bool jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    std::vector<Eigen::VectorXd> points;
    const std::vector<CostEvaluation> e = Sweep(z, jacobian, &points);
    Fill(e[0], residuals);
    if (jacobian) {
      Eigen::VectorXd rp(m), rm(m);
      for (int i = 0; i < d; ++i) {
        Fill(e[1 + 2 * i], rp.data());
        Fill(e[2 + 2 * i], rm.data());
        const double h = points[1 + 2 * i][i] - points[2 + 2 * i][i];
        for (int r = 0; r < m; ++r) jacobians[0][r * d + i] = h > 0.0 ? (rp[r] - rm[r]) / h : 0.0;
      }
    }
    return true;
  }

  bool has_best() const { return has_best_; }
  const Eigen::VectorXd& best_z() const { return best_z_; }
  const CostEvaluation& best() const { return best_; }

 private:
  // The evaluations at z (clamped into the box) and, with probes, at its central-difference
  // probes (one-sided at a bound: no probe leaves the box); *points receives the points.
  // Points already evaluated are not simulated again: each round of the augmented
  // Lagrangian starts where the last one ended, and the first where the multiplier
  // estimate swept.
  std::vector<CostEvaluation> Sweep(const Eigen::VectorXd& z_in, bool probes,
                                    std::vector<Eigen::VectorXd>* points) const {
    const int d = cost_.dimension();
    const Eigen::VectorXd z = z_in.cwiseMax(lo_).cwiseMin(hi_);
    *points = {z};
    if (probes) {
      for (int i = 0; i < d; ++i) {
        Eigen::VectorXd plus = z, minus = z;
        plus[i] = std::min(hi_[i], z[i] + step_[i]);
        minus[i] = std::max(lo_[i], z[i] - step_[i]);
        points->push_back(plus);
        points->push_back(minus);
      }
      if (!last_sweep_.empty() && last_sweep_z_ == z) return last_sweep_;
    }
    const CostEvaluation* known = Find(z);
    if (known && !probes) return {*known};
    // A Jacobian at a point just evaluated alone (an accepted step): only the probes are new.
    const size_t first = known ? 1 : 0;
    const std::vector<Eigen::VectorXd> fresh_points(points->begin() + static_cast<long>(first), points->end());
    const std::vector<CostEvaluation> fresh = evaluator_->Run("local", 0, count_, fresh_points, threads_, summary_);
    count_ += static_cast<long>(fresh_points.size());
    for (size_t p = 0; p < fresh_points.size(); ++p) Track(fresh_points[p], fresh[p]);
    std::vector<CostEvaluation> e;
    if (known) e.push_back(*known);
    e.insert(e.end(), fresh.begin(), fresh.end());
    if (!known) centres_.emplace_back(z, e[0]);
    if (probes) {
      last_sweep_z_ = z;
      last_sweep_ = e;
    }
    return e;
  }

  void Fill(const CostEvaluation& e, double* r) const {
    cost_.Residuals(e, r);
    // Hard constraints enter through the augmented Lagrangian (Ceres has only bounds).
    const double root = std::sqrt(penalty_);
    for (int c = 0; c < constraints_; ++c) {
      const double shifted = e.constraints[c] + kConstraintMargin + multipliers_[c] / penalty_;
      r[cost_.num_residuals() + c] = root * std::max(0.0, shifted);
    }
  }
  void Track(const Eigen::VectorXd& z, const CostEvaluation& e) const {
    if (!has_best_ || IsBetter(e, best_)) {
      best_ = e;
      best_z_ = z;
      has_best_ = true;
    }
  }

  const TuningProblem& cost_;
  Evaluator* evaluator_;
  StageSummary* summary_;
  int threads_;
  Eigen::VectorXd lo_, hi_, step_;
  int constraints_;
  Eigen::VectorXd multipliers_;
  double penalty_ = kInitialPenalty;
  mutable long count_ = 0;
  mutable std::vector<std::pair<Eigen::VectorXd, CostEvaluation>> centres_;
  mutable Eigen::VectorXd last_sweep_z_;
  mutable std::vector<CostEvaluation> last_sweep_;  // at last_sweep_z_ and its probes
  mutable std::exception_ptr error_;
  mutable bool has_best_ = false;
  mutable Eigen::VectorXd best_z_;
  mutable CostEvaluation best_;
};

// Stops Ceres on Ctrl-C, or once the residuals have caught an exception.
class StopCallback : public ceres::IterationCallback {
 public:
  StopCallback(const std::atomic<bool>* flag, const LocalResiduals* residuals)
      : flag_(flag), residuals_(residuals) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    const bool stop = (flag_ && flag_->load()) || residuals_->error();
    return stop ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::atomic<bool>* flag_;
  const LocalResiduals* residuals_;
};

}  // namespace

void Tune(const TunerOptions& options, const TuningProblem& cost, TunerSummary* summary) {
  const TuningSettings& settings = options.settings;
  const int threads = std::max(1, options.threads);
  Evaluator evaluator(cost, options);
  *summary = TunerSummary();

  // The baseline gains, clamped into the box: the reference every stage must beat.
  StageSummary initial_stage;
  summary->initial_z = cost.space().FromGains(cost.space().base());
  evaluator.BeginStage("initial", 1);
  summary->initial = evaluator.Run("initial", 0, 0, {summary->initial_z}, threads, &initial_stage).front();
  summary->best = summary->initial;
  summary->best_z = summary->initial_z;

  // Global stage: islands in parallel, each with its own seed; the best is kept
  // (ties go to the lower island, so the result does not depend on timing).
  evaluator.BeginStage("global", settings.evaluations);
  std::vector<Island> islands(settings.islands);
  const int concurrent = std::min(settings.islands, threads);
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int i = next++; i < settings.islands; i = next++) {
      Island& s = islands[i];
      s.index = i;
      s.threads = std::max(1, threads / concurrent);
      s.evaluator = &evaluator;
      s.summary = &summary->global;
      s.interrupt = options.interrupt;
      RunIsland(settings, cost, summary->initial_z, &s);
    }
  };
  std::vector<std::thread> workers;
  for (int w = 0; w < concurrent; ++w) workers.emplace_back(worker);
  for (std::thread& w : workers) w.join();
  std::vector<std::string> reasons;
  for (Island& s : islands) {
    if (s.error) std::rethrow_exception(s.error);
    const std::string reason = DescribeResult(s.result);
    if (std::find(reasons.begin(), reasons.end(), reason) == reasons.end()) reasons.push_back(reason);
    if (s.has_best && IsBetter(s.best, summary->best)) {
      summary->best = s.best;
      summary->best_z = s.best_z;
    }
  }
  summary->interrupted = options.interrupt && options.interrupt->load();
  std::string termination;
  for (const std::string& r : reasons) termination += (termination.empty() ? "" : "; ") + r;
  summary->global.termination = summary->interrupted ? "interrupted" : termination;
  summary->global.best_cost = summary->best.cost;
  summary->global.wall_time = evaluator.StageElapsed();

  if (!settings.local || summary->interrupted) return;

  // Local stage from the global best.
  // Roughly one Jacobian (2d + 1 points) and one trial step per iteration.
  evaluator.BeginStage("local", static_cast<long>(settings.local_iterations + 1) * (2 * cost.dimension() + 2));
  Eigen::VectorXd z = cost.space().Clamp(summary->best_z);  // a start Ceres accepts as feasible
  auto* residuals = new LocalResiduals(cost, &evaluator, &summary->local, settings, threads);
  ceres::Problem problem;
  problem.AddResidualBlock(residuals, nullptr, z.data());
  const Eigen::VectorXd lo = cost.space().LowerBounds(), hi = cost.space().UpperBounds();
  for (int i = 0; i < cost.dimension(); ++i) {
    problem.SetParameterLowerBound(z.data(), i, lo[i]);
    problem.SetParameterUpperBound(z.data(), i, hi[i]);
  }
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  // With bounds Ceres follows a projected step by a line search that needs a Jacobian
  // (2d + 1 simulations) per trial; the box projection alone is enough here.
  solver.max_num_line_search_step_size_iterations = 0;
  solver.num_threads = 1;  // parallelism is inside the residual's finite differences
  // The iteration budget is the limit: Ceres's default tolerances would stop the small
  // steps of a nearly converged round early.
  solver.function_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  StopCallback stop(options.interrupt, residuals);
  solver.callbacks.push_back(&stop);

  // Without constraints one solve takes the whole budget; with them, rounds of
  // kIterationsPerRound Ceres iterations alternate with multiplier updates.
  const int constraints = cost.num_constraints();
  Eigen::VectorXd multipliers =
      constraints > 0 ? residuals->FirstOrderMultipliers(z) : Eigen::VectorXd::Zero(0);
  double penalty = kInitialPenalty;
  double previous_violation = std::numeric_limits<double>::infinity();
  int iterations_left = settings.local_iterations;
  const double default_radius = solver.initial_trust_region_radius;
  int rounds = 0;
  ceres::Solver::Summary ceres_summary;
  while (iterations_left > 0) {
    residuals->SetLagrangian(multipliers, penalty);
    solver.max_num_iterations = constraints > 0 ? std::min(iterations_left, kIterationsPerRound) : iterations_left;
    ceres_summary = ceres::Solver::Summary();
    ceres::Solve(solver, &problem, &ceres_summary);
    ++rounds;
    if (residuals->error()) std::rethrow_exception(residuals->error());
    if (options.interrupt && options.interrupt->load()) break;
    // Iteration 0 (the start) counts as a successful step in Ceres's summary, not here.
    const int used = ceres_summary.iterations.empty() ? 1 : ceres_summary.iterations.back().iteration;
    iterations_left -= std::max(1, used);
    if (constraints == 0) break;
    // The multiplier update needs g at the round's result, which its last evaluations hold.
    const CostEvaluation* at_result = residuals->Find(z);
    if (!at_result) break;  // not evaluated as a centre: nothing sound to update from
    double violation = 0.0, moved = 0.0;
    for (int c = 0; c < constraints; ++c) {
      const double g = at_result->constraints[c] + kConstraintMargin;
      const double updated = std::max(0.0, multipliers[c] + penalty * g);
      moved = std::max(moved, std::abs(updated - multipliers[c]) / (1.0 + multipliers[c]));
      multipliers[c] = updated;
      violation = std::max(violation, g);
    }
    // Converged with multipliers that no longer move: another round would repeat this one.
    if (ceres_summary.termination_type == ceres::CONVERGENCE && moved < 1e-9) break;
    const double previous_penalty = penalty;
    if (violation > 0.25 * previous_violation) penalty = std::min(kMaximumPenalty, 10.0 * penalty);
    previous_violation = violation;
    // The next round goes on with the trust region this one ended with: restarting from
    // Ceres's default would spend its first steps shrinking it again. Not after a failed
    // round, a collapsed radius or a steeper penalty: those start over.
    const double radius = ceres_summary.iterations.empty() ? 0.0 : ceres_summary.iterations.back().trust_region_radius;
    const bool carry = ceres_summary.termination_type != ceres::FAILURE && penalty == previous_penalty &&
                       radius >= kSmallestCarriedRadius;
    solver.initial_trust_region_radius = carry ? std::min(radius, solver.max_trust_region_radius) : default_radius;
  }
  summary->interrupted = options.interrupt && options.interrupt->load();
  const std::string last = ceres::TerminationTypeToString(ceres_summary.termination_type) +
                           std::string(": ") + ceres_summary.message;
  summary->local.termination =
      summary->interrupted ? "interrupted"
      : constraints > 0    ? "augmented Lagrangian, " + std::to_string(rounds) + " round(s); last: " + last
                           : last;
  if (residuals->has_best() && IsBetter(residuals->best(), summary->best)) {
    summary->best = residuals->best();
    summary->best_z = residuals->best_z();
  }
  summary->local.best_cost = residuals->has_best() ? residuals->best().cost : summary->best.cost;
  summary->local.wall_time = evaluator.StageElapsed();
}

std::string TunerSummary::BriefReport() const {
  std::ostringstream out;
  out << "baseline cost " << initial.cost << "; global: " << global.evaluations << " evaluations, best "
      << global.best_cost << " (" << global.termination << ")";
  if (local.termination != "not run") {
    out << "; local: " << local.evaluations << " evaluations, best " << local.best_cost << " ("
        << local.termination << ")";
  }
  out << "; result " << best.cost << (best.feasible() ? "" : " (infeasible)");
  return out.str();
}

}  // namespace tstune
