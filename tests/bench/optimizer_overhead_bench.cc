// The optimizers' own time: a whole tuning (1200 evaluations, one island, no polish or
// local stage, one thread) on a problem that costs nothing to evaluate, so what is
// measured is the search itself: the surrogate's model fits and candidate scoring,
// CMA-ES's updates, NLopt's bookkeeping. Set against a simulation (73.6 ms for the
// paper's 20 s sampled run, docs/scaling.md) it says what each optimizer adds per
// evaluation. Wall clock.
//   build/tests/bench/optimizer_overhead_bench
// "time_per_evaluation" is the run's wall time over its evaluations.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "tstune/optim/problem.h"
#include "tstune/optim/tuner.h"

namespace tstune {
namespace {

constexpr int kDimension = 14;  // the paper's tuned gains
constexpr long kEvaluations = 1200;

// A shifted Rastrigin-like bowl in the unit box with one linear constraint: cheap, many
// local minima (the searches keep restarting and fitting as on the tuning cost), and a
// constraint active at the optimum (the constraint models and AUGLAG have work to do).
class CheapProblem final : public Problem {
 public:
  Eigen::VectorXd LowerBounds() const override { return Eigen::VectorXd::Zero(kDimension); }
  Eigen::VectorXd UpperBounds() const override { return Eigen::VectorXd::Ones(kDimension); }
  Eigen::VectorXd StartPoint() const override { return Eigen::VectorXd::Constant(kDimension, 0.5); }
  int num_constraints() const override { return 1; }
  int num_residuals() const override { return kDimension; }
  std::vector<Evaluation> EvaluateBatch(const std::vector<Eigen::VectorXd>& points, int /*threads*/) const override {
    std::vector<Evaluation> out;
    for (const Eigen::VectorXd& z : points) {
      Evaluation e;
      double sum = 0.0;
      for (int i = 0; i < kDimension; ++i) {
        const double x = z[i] - 0.3;
        const double term = x * x + 0.01 * (1.0 - std::cos(20.0 * x));
        e.residuals.push_back(std::sqrt(2.0 * term));
        e.cost += term;
        sum += z[i];
      }
      e.constraints = {0.35 * kDimension - sum};  // sum z >= 0.35 d: the bowl's centre is outside
      out.push_back(e);
    }
    return out;
  }
};

const char* const kAlgorithms[] = {"RBF_DYCORS", "PAGMO_CMAES", "PAGMO_CMAES_IPOP", "GN_CRS2_LM", "LN_BOBYQA"};

void BM_WholeTuning(benchmark::State& state) {
  const CheapProblem problem;
  TunerOptions options;
  options.algorithm = kAlgorithms[state.range(0)];
  options.islands = 1;
  options.evaluations = kEvaluations;
  options.local = false;
  options.polish_share = 0.0;
  options.threads = 1;
  long evaluations = 0;
  for (auto _ : state) {
    TunerSummary summary;
    Tune(options, problem, &summary);
    evaluations += 1 + summary.global.evaluations;
    benchmark::DoNotOptimize(summary.best.cost);
  }
  state.SetLabel(options.algorithm);
  // Evaluations per second, inverted: seconds per evaluation (printed with its SI prefix).
  state.counters["time_per_evaluation"] =
      benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_WholeTuning)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace tstune

BENCHMARK_MAIN();
