// Global stage: one NLopt search per island, the islands in parallel.
#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "optim/nlopt_handle.h"
#include "optim/stages.h"
#include "tstune/optim/algorithms.h"

namespace tstune {
namespace {

struct Island {
  int index = 0;
  int threads = 1;
  long count = 0;  // evaluations so far: the next history index
  Evaluator* evaluator = nullptr;
  StageSummary* summary = nullptr;
  const std::atomic<bool>* interrupt = nullptr;
  const NloptHandle* opt = nullptr;  // the search being run (to stop it)
  Eigen::VectorXd last_z;
  Evaluation last;
  bool has_last = false;
  Incumbent best;
  std::exception_ptr error;
  nlopt_result result = NLOPT_FAILURE;

  const Evaluation& EvaluateAt(unsigned n, const double* x) {
    const Eigen::Map<const Eigen::VectorXd> z(x, n);
    if (has_last && last_z == z) return last;  // NLopt asks f and each g at one x
    last = evaluator->Run("global", index, count, {z}, threads, summary).front();
    ++count;
    last_z = z;
    has_last = true;
    best.Offer(last_z, last);
    return last;
  }
  void Stop() const {
    if (opt) opt->ForceStop();
  }
};

// What a callback reads from the evaluation at x: the cost, or one constraint.
struct CostQuery {
  Island* island;
  double Read(const Evaluation& e) const { return e.cost; }
};
struct ConstraintQuery {
  Island* island;
  int index;
  double Read(const Evaluation& e) const { return e.constraints[index]; }
};

// The NLopt callback for a query. Exceptions must not cross NLopt (it would turn them
// into a bare "failure"): keep the first, stop the search, rethrow after nlopt_optimize.
template <class Query>
double Callback(unsigned n, const double* x, double* /*gradient*/, void* data) {
  const Query& query = *static_cast<const Query*>(data);
  Island& s = *query.island;
  try {
    if (s.interrupt && s.interrupt->load()) {
      s.Stop();
      return HUGE_VAL;
    }
    return query.Read(s.EvaluateAt(n, x));
  } catch (...) {
    if (!s.error) s.error = std::current_exception();
    s.Stop();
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

const GlobalAlgorithm& AlgorithmOf(const TunerOptions& options) {
  const GlobalAlgorithm* algorithm = FindGlobalAlgorithm(options.algorithm);
  if (!algorithm) throw std::invalid_argument("Tune: unknown global algorithm \"" + options.algorithm + "\"");
  return *algorithm;
}

// Island 0 starts from the problem's start point, the others from seeded random points.
Eigen::VectorXd IslandStart(const TunerOptions& options, const Problem& problem, int island) {
  Eigen::VectorXd x = problem.StartPoint();
  if (island == 0) return x;
  const Eigen::VectorXd lo = problem.LowerBounds(), hi = problem.UpperBounds();
  std::mt19937_64 rng(options.seed * 1000003ULL + static_cast<std::uint64_t>(island));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < problem.dimension(); ++i) x[i] = lo[i] + (hi[i] - lo[i]) * unit(rng);
  return x;
}

void RunIsland(const TunerOptions& options, const Problem& problem, Island* s) {
  const unsigned d = static_cast<unsigned>(problem.dimension());
  const GlobalAlgorithm& algorithm = AlgorithmOf(options);
  const int constraints = problem.num_constraints();
  const long per_island = options.evaluations / options.islands + (s->index < options.evaluations % options.islands ? 1 : 0);
  const Eigen::VectorXd lo = problem.LowerBounds(), hi = problem.UpperBounds();
  const bool wrap = constraints > 0 && !algorithm.takes_constraints;
  NloptHandle opt(wrap ? NLOPT_AUGLAG : static_cast<nlopt_algorithm>(algorithm.nlopt), d);
  if (wrap) {
    // AUGLAG around the chosen algorithm (always with a local optimizer: 2.7.1 crashes without).
    NloptHandle inner(static_cast<nlopt_algorithm>(algorithm.nlopt), d);
    inner.SetFtolRel(1e-6);
    // AUGLAG hands its inner optimizer what is left after x0, and NLopt reads a limit of 0
    // as none: bound the inner one itself.
    inner.SetMaxEval(per_island);
    inner.SetBounds(lo, hi);
    opt.SetBounds(lo, hi);
    opt.SetLocalOptimizer(inner);
  } else {
    opt.SetBounds(lo, hi);
  }
  opt.SetMaxEval(per_island);
  if (options.time_limit > 0.0) opt.SetMaxTime(options.time_limit);
  CostQuery cost{s};
  opt.SetMinObjective(Callback<CostQuery>, &cost);
  std::vector<ConstraintQuery> queries(constraints);
  for (int c = 0; c < constraints; ++c) {
    queries[c] = {s, c};
    opt.AddInequalityConstraint(Callback<ConstraintQuery>, &queries[c]);
  }
  Eigen::VectorXd x = IslandStart(options, problem, s->index);
  nlopt_srand(options.seed * 7919ULL + static_cast<std::uint64_t>(s->index));  // thread-local in NLopt
  s->opt = &opt;
  if (per_island <= 1) {
    // One evaluation: the start itself (AUGLAG would have nothing left to limit its inner search).
    Callback<CostQuery>(d, x.data(), nullptr, &cost);
    s->result = NLOPT_MAXEVAL_REACHED;
  } else {
    double f = 0.0;
    s->result = nlopt_optimize(opt.get(), x.data(), &f);
  }
  s->opt = nullptr;
}

// The islands' terminations, each distinct one once, in island order.
std::string Termination(const std::vector<Island>& islands) {
  std::vector<std::string> reasons;
  for (const Island& s : islands) {
    const std::string reason = DescribeResult(s.result);
    if (std::find(reasons.begin(), reasons.end(), reason) == reasons.end()) reasons.push_back(reason);
  }
  std::string termination;
  for (const std::string& r : reasons) termination += (termination.empty() ? "" : "; ") + r;
  return termination;
}

}  // namespace

void RunGlobalStage(const TunerOptions& options, const Problem& problem, Evaluator* evaluator,
                    TunerSummary* summary, Incumbent* best) {
  const int threads = std::max(1, options.threads);
  AlgorithmOf(options);  // an unknown name fails here, not inside a worker
  std::vector<Island> islands(options.islands);
  const int concurrent = std::min(options.islands, threads);
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int i = next++; i < options.islands; i = next++) {
      Island& s = islands[i];
      s.index = i;
      s.threads = std::max(1, threads / concurrent);
      s.evaluator = evaluator;
      s.summary = &summary->global;
      s.interrupt = options.interrupt;
      try {
        RunIsland(options, problem, &s);
      } catch (...) {
        if (!s.error) s.error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> workers;
  for (int w = 0; w < concurrent; ++w) workers.emplace_back(worker);
  for (std::thread& w : workers) w.join();
  // Ties go to the lower island, so that the result does not depend on timing.
  for (const Island& s : islands) {
    if (s.error) std::rethrow_exception(s.error);
    best->Offer(s.best);
  }
  summary->global.termination = Termination(islands);
}

}  // namespace tstune
