// An NLopt island: one nlopt_optimize over the box, AUGLAG around algorithms that do not
// take constraints. The island's budget is exact: NLopt's maxeval is a hint that AUGLAG
// overruns (its inner searches each get the limit), so the callback itself refuses, and
// stops the search at, the first evaluation past the budget.
#include <nlopt.h>

#include <cmath>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include "optim/island.h"
#include "optim/nlopt_handle.h"

namespace tstune {
namespace {

struct NloptIsland {
  Island* island = nullptr;
  const NloptHandle* opt = nullptr;  // the search being run (to stop it)
  Eigen::VectorXd last_z;
  Evaluation last;
  bool has_last = false;
  bool budget_reached = false;

  // The evaluation at x, or nullptr when the budget is spent (the search is stopped).
  const Evaluation* EvaluateAt(unsigned n, const double* x) {
    const Eigen::Map<const Eigen::VectorXd> z(x, n);
    if (has_last && last_z == z) return &last;  // NLopt asks f and each g at one x
    if (island->count >= island->budget) {
      budget_reached = true;
      Stop();
      return nullptr;
    }
    last = island->evaluator->Run(island->stage, island->index, island->count, {z}, island->threads, island->summary)
               .front();
    ++island->count;
    last_z = z;
    has_last = true;
    island->best.Offer(last_z, last);
    return &last;
  }
  void Stop() const {
    if (opt) opt->ForceStop();
  }
};

// What a callback reads from the evaluation at x: the cost, or one constraint.
struct CostQuery {
  NloptIsland* island;
  double Read(const Evaluation& e) const { return e.cost; }
};
struct ConstraintQuery {
  NloptIsland* island;
  int index;
  double Read(const Evaluation& e) const { return e.constraints[index]; }
};

// The NLopt callback for a query. Exceptions must not cross NLopt (it would turn them
// into a bare "failure"): keep the first, stop the search, rethrow after nlopt_optimize.
template <class Query>
double Callback(unsigned n, const double* x, double* /*gradient*/, void* data) {
  const Query& query = *static_cast<const Query*>(data);
  NloptIsland& s = *query.island;
  try {
    if (s.island->Interrupted()) {
      s.Stop();
      return HUGE_VAL;
    }
    const Evaluation* e = s.EvaluateAt(n, x);
    return e ? query.Read(*e) : HUGE_VAL;
  } catch (...) {
    if (!s.island->error) s.island->error = std::current_exception();
    s.Stop();
    return HUGE_VAL;
  }
}

Termination TerminationOf(nlopt_result r) {
  using Reason = Termination::Reason;
  switch (r) {
    case NLOPT_MAXEVAL_REACHED: return {Reason::kBudgetReached};
    case NLOPT_MAXTIME_REACHED: return {Reason::kTimeLimit};
    case NLOPT_FORCED_STOP: return {Reason::kStopped};
    case NLOPT_STOPVAL_REACHED: return {Reason::kTargetReached};
    case NLOPT_FTOL_REACHED: return {Reason::kConvergedCost};
    case NLOPT_XTOL_REACHED: return {Reason::kConvergedParameters};
    case NLOPT_SUCCESS: return {Reason::kConverged};
    default: {
      Termination failure{Reason::kFailure};
      failure.detail = std::string("NLopt failure (") + nlopt_result_to_string(r) + ")";
      return failure;
    }
  }
}

}  // namespace

Eigen::VectorXd IslandStart(std::uint64_t seed, const Problem& problem, int island) {
  Eigen::VectorXd x = problem.StartPoint();
  if (island == 0) return x;
  const Eigen::VectorXd lo = problem.LowerBounds(), hi = problem.UpperBounds();
  std::mt19937_64 rng(seed * 1000003ULL + static_cast<std::uint64_t>(island));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < problem.dimension(); ++i) x[i] = lo[i] + (hi[i] - lo[i]) * unit(rng);
  return x;
}

void RunNloptIsland(const GlobalAlgorithm& algorithm, const Problem& problem, Island* island) {
  const unsigned d = static_cast<unsigned>(problem.dimension());
  const int constraints = problem.num_constraints();
  const long budget = island->budget;
  const Eigen::VectorXd lo = problem.LowerBounds(), hi = problem.UpperBounds();
  const bool wrap = constraints > 0 && !algorithm.takes_constraints;
  // The callback refuses the evaluation past the budget; NLopt's own limit above it.
  const long nlopt_limit = island->own_count_only ? 4 * budget + 16 : budget;
  NloptHandle opt(wrap ? NLOPT_AUGLAG : static_cast<nlopt_algorithm>(algorithm.nlopt), d);
  if (wrap) {
    // AUGLAG around the chosen algorithm (always with a local optimizer: 2.7.1 crashes without).
    NloptHandle inner(static_cast<nlopt_algorithm>(algorithm.nlopt), d);
    inner.SetFtolRel(1e-6);
    // AUGLAG hands its inner optimizer what is left after x0, and NLopt reads a limit of 0
    // as none: bound the inner one itself.
    inner.SetMaxEval(nlopt_limit);
    inner.SetBounds(lo, hi);
    if (island->initial_step > 0.0) inner.SetInitialStep(island->initial_step * (hi - lo));
    opt.SetBounds(lo, hi);
    opt.SetLocalOptimizer(inner);
  } else {
    opt.SetBounds(lo, hi);
  }
  if (island->initial_step > 0.0) opt.SetInitialStep(island->initial_step * (hi - lo));
  opt.SetMaxEval(nlopt_limit);
  if (island->time_limit > 0.0) opt.SetMaxTime(island->time_limit);
  NloptIsland s;
  s.island = island;
  CostQuery cost{&s};
  opt.SetMinObjective(Callback<CostQuery>, &cost);
  std::vector<ConstraintQuery> queries(constraints);
  for (int c = 0; c < constraints; ++c) {
    queries[c] = {&s, c};
    opt.AddInequalityConstraint(Callback<ConstraintQuery>, &queries[c]);
  }
  Eigen::VectorXd x = island->start.size() ? island->start : IslandStart(island->seed, problem, island->index);
  nlopt_srand(island->seed * 7919ULL + static_cast<std::uint64_t>(island->index));  // thread-local in NLopt
  s.opt = &opt;
  nlopt_result result = NLOPT_MAXEVAL_REACHED;
  if (budget <= 1) {
    // One evaluation: the start itself (AUGLAG would have nothing left to limit its inner search).
    if (budget == 1) Callback<CostQuery>(d, x.data(), nullptr, &cost);
  } else {
    double f = 0.0;
    result = nlopt_optimize(opt.get(), x.data(), &f);
  }
  s.opt = nullptr;
  if (s.budget_reached && result == NLOPT_FORCED_STOP) result = NLOPT_MAXEVAL_REACHED;
  island->termination = TerminationOf(result);
}

}  // namespace tstune
