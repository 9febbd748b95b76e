// The tuner on synthetic generic problems: it finds a known constrained optimum without
// ever leaving the box, respects its budget, stops on a bound, is reproducible for a seed
// whatever the thread count, and rethrows what the problem throws. Links only the optim
// layer.
#include "tstune/optim/tuner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "optim/deb_fitness.h"
#include "optim/evaluator.h"
#include "optim/island.h"
#include "optim/lagrangian_fitness.h"
#include "optim/summary_brief.h"
#include "optim/synthetic_problem.h"
#include "tstune/optim/algorithms.h"

namespace tstune {
namespace {

using test::QuadraticProblem;
using test::SlowProblem;
using test::SyntheticOptions;
using test::TwoBowlProblem;

using Reason = Termination::Reason;

// True when one of the stage's terminations (or its islands') is for reason.
bool StoppedFor(const StageSummary& stage, Reason reason) {
  return std::any_of(stage.terminations.begin(), stage.terminations.end(),
                     [&](const Termination& t) { return t.reason == reason; });
}

void ExpectEveryPointInsideTheBox(const QuadraticProblem& problem) {
  const Eigen::VectorXd lo = problem.LowerBounds(), hi = problem.UpperBounds();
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
  EXPECT_NEAR(summary.best.cost, 2.0, 2e-3) << test::Brief(summary);
  EXPECT_LT(summary.best.cost, summary.initial.cost);
  EXPECT_FALSE(summary.interrupted);
  EXPECT_FALSE(StoppedFor(summary.global, Reason::kFailure)) << test::Brief(summary);
  EXPECT_TRUE(summary.local.ran());
  EXPECT_GT(summary.local.evaluations, 0);
  // The budget is the total: the start point, the islands, the polish and the local stage.
  EXPECT_LE(1 + summary.global.evaluations + summary.polish.evaluations + summary.local.evaluations,
            options.evaluations);
  EXPECT_EQ(static_cast<long>(problem.evaluated().size()),
            1 + summary.global.evaluations + summary.polish.evaluations + summary.local.evaluations);
  EXPECT_GT(summary.global.evaluations, options.evaluations / 2);
  ExpectEveryPointInsideTheBox(problem);
}

// The local stage's augmented Lagrangian (src/optim/local_stage.cc) carries the global stage's point,
// feasible but 0.04 short of the optimum along the limit, onto the limit: a plain penalty
// made Levenberg-Marquardt crawl there (15 iterations got 2.00818 -> 2.0035).
TEST(Tuner, LocalStageRefinesOntoAnActiveConstraint) {
  const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/true);
  TunerOptions options = SyntheticOptions();
  options.algorithm = "GN_CRS2_LM";  // AUGLAG(CRS2) ends 0.04 short along the limit
  options.polish_share = 0.0;        // the local stage from the global stage's point
  TunerSummary summary;
  Tune(options, problem, &summary);
  ASSERT_EQ(summary.best_z.size(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(summary.best_z[i], kConstrainedOptimum[i], 1e-2) << i;
  EXPECT_TRUE(summary.best.feasible());
  EXPECT_LT(summary.best.cost, summary.global.best_cost - 1e-3) << test::Brief(summary);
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

// The local stage on smooth stand-ins (local_view.h): on a cost with a kink at its
// optimum, Levenberg-Marquardt on the smooth residuals gets closer than on the exact
// ones (from AUGLAG(CRS2)'s 2.01349: 2.00041 against 2.00673), the constraint's stand-in
// (biased by +0.05) is anchored to the exact constraint, and the result is ranked by the
// exact cost.
TEST(Tuner, LocalStageFitsSmoothStandInsAndRanksByTheExactCost) {
  // Optimum: anywhere on z0 + z1 = 3 with z0, z1 <= 2.5, z2 = 0.8; cost 5 - 3 = 2.
  TunerSummary smooth, exact;
  for (bool use_smooth : {true, false}) {
    const test::KinkedProblem problem(kBeyondTheConstraint, /*constrained=*/true);
    TunerOptions options = SyntheticOptions();
    options.algorithm = "GN_CRS2_LM";
    options.polish_share = 0.0;  // the local stage from the global stage's point
    options.local_smooth = use_smooth;
    TunerSummary& summary = use_smooth ? smooth : exact;
    Tune(options, problem, &summary);
    ASSERT_EQ(summary.best_z.size(), 3);
    EXPECT_TRUE(summary.best.feasible()) << test::Brief(summary);
    EXPECT_EQ(summary.best.cost, problem.At(summary.best_z).cost);  // the exact cost, not the stand-in's
  }
  EXPECT_LT(smooth.best.cost, smooth.global.best_cost) << test::Brief(smooth);
  EXPECT_NEAR(smooth.best.cost, 2.0, 1e-3) << test::Brief(smooth);
  EXPECT_LT(smooth.best.cost, exact.best.cost) << test::Brief(smooth) << "\n" << test::Brief(exact);
}

// The polish stage (BOBYQA from the global best) descends from where a short global
// stage left off, onto the active constraint, and keeps within its share.
TEST(Tuner, PolishStageDescendsFromTheGlobalBest) {
  const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/true);
  TunerOptions options = SyntheticOptions();
  options.algorithm = "GN_ISRES";  // ends well short of the optimum on 60 evaluations
  options.evaluations = 200;
  options.polish_share = 0.7;
  options.polish_after_per_gain = 20;  // 60 for the global stage, then the polish stage 139
  options.local = false;
  TunerSummary summary;
  Tune(options, problem, &summary);
  EXPECT_GT(summary.global.best_cost, 2.01) << test::Brief(summary);
  EXPECT_TRUE(summary.polish.ran());
  EXPECT_LE(summary.polish.evaluations, 139);  // 0.7 * 199
  EXPECT_GT(summary.polish.evaluations, 0);
  ASSERT_EQ(summary.best_z.size(), 3);
  EXPECT_TRUE(summary.best.feasible());
  // From ISRES's 2.17 to within 0.5 % of the optimum (2.00509 with the default first step).
  EXPECT_NEAR(summary.best.cost, 2.0, 1e-2) << test::Brief(summary);
  EXPECT_EQ(summary.best.cost, summary.polish.best_cost);
  EXPECT_EQ(static_cast<long>(problem.evaluated().size()), 1 + summary.global.evaluations + summary.polish.evaluations);
  ExpectEveryPointInsideTheBox(problem);
}

// A polish search that converges before its budget starts again from its best, and the
// stage stops at the first search that gains nothing: it never loops on a converged point.
TEST(Tuner, PolishStageRestartsWhileItGains) {
  const QuadraticProblem problem(Eigen::Vector3d(1.0, 1.2, 0.8), /*constrained=*/false);
  TunerOptions options = SyntheticOptions();
  options.algorithm = "GN_ISRES";
  options.evaluations = 2000;
  options.polish_share = 0.9;
  options.polish_after_per_gain = 20;
  options.local = false;
  TunerSummary summary;
  Tune(options, problem, &summary);
  ASSERT_TRUE(summary.polish.ran());
  EXPECT_GT(summary.polish.terminations[0].searches, 1) << test::Brief(summary);
  EXPECT_LT(summary.polish.evaluations, 1799) << test::Brief(summary);  // stopped before its budget
  EXPECT_LT(summary.best.cost, 1e-8) << test::Brief(summary);
  EXPECT_EQ(static_cast<long>(problem.evaluated().size()), 1 + summary.global.evaluations + summary.polish.evaluations);
}

// A short ISRES global stage, then the polish stage on half the budget after 10 global
// evaluations per gain (30), no local stage: at 100 the polish stage gets 49, at 200 99.
TunerOptions IsresThenPolish(long evaluations) {
  TunerOptions options = SyntheticOptions();
  options.algorithm = "GN_ISRES";
  options.evaluations = evaluations;
  options.polish_share = 0.5;
  options.polish_after_per_gain = 10;
  options.local = false;
  return options;
}

// The polish stage's first trust region is tuning.polish.step of each box width: BOBYQA's
// first points step from the stage's start along one coordinate by exactly that much.
TEST(Tuner, PolishStageStepsFirstByItsShareOfTheBox) {
  for (const double step : {0.02, 0.04}) {
    const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/true);
    TunerOptions options = IsresThenPolish(100);  // 50 for the global stage, 49 for the polish stage
    options.polish_step = step;
    TunerSummary summary;
    Tune(options, problem, &summary);
    ASSERT_GT(summary.polish.evaluations, 3) << test::Brief(summary);
    const std::vector<Eigen::VectorXd> points = problem.evaluated();
    const Eigen::VectorXd width = problem.UpperBounds() - problem.LowerBounds();
    const size_t first = 1 + static_cast<size_t>(summary.global.evaluations);
    // Among the stage's first points, one lies a step from an earlier point along one
    // coordinate (its start is the global best; NLopt's rescaling may ask it again, a
    // rounding away).
    int matches = 0;
    for (size_t k = first; k < first + 4; ++k) {
      for (size_t j = 0; j < k; ++j) {
        const Eigen::VectorXd delta = (points[k] - points[j]).cwiseAbs();
        int still = 0, by_step = 0;
        for (int i = 0; i < 3; ++i) {
          if (delta[i] < 1e-9 * width[i]) ++still;
          if (std::abs(delta[i] - step * width[i]) < 1e-9 * width[i]) ++by_step;
        }
        if (still == 2 && by_step == 1) ++matches;
      }
    }
    EXPECT_GE(matches, 1) << "step " << step << ": none of the first polish points is one step of " << step
                          << " box from an earlier point";
  }
}

// The polish stage counts only new evaluations: the points AUGLAG asks again (each outer
// iteration starts its inner search at the last point; the cache answers) do not end a
// search before its budget. Here one search spends all 99; counting the repeats as NLopt
// does, it stopped short and needed a second.
TEST(Tuner, PolishStageSpendsItsBudgetOnNewPointsInOneSearch) {
  const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/true);
  const TunerOptions options = IsresThenPolish(200);  // 100 for the global stage, 99 for the polish stage
  TunerSummary summary;
  Tune(options, problem, &summary);
  EXPECT_EQ(summary.polish.evaluations, 99) << test::Brief(summary);
  EXPECT_EQ(summary.polish.terminations, std::vector<Termination>{{Reason::kBudgetReached}}) << test::Brief(summary);
  EXPECT_NEAR(summary.best.cost, 2.0, 1e-2) << test::Brief(summary);
}

// The budget is the total, never passed, whatever the algorithm (NLopt's AUGLAG used to
// overrun maxeval: its inner searches each got the limit) and with or without the local stage.
TEST(Tuner, TotalBudgetIsNeverPassed) {
  for (const char* algorithm : {"auto", "GN_CRS2_LM", "GN_ISRES", "PAGMO_CMAES", "PAGMO_SADE"}) {
    for (const bool constrained : {false, true}) {
      for (const bool local : {false, true}) {
        for (const double polish : {0.0, 0.4}) {
          for (const long budget : {2L, 3L, 4L, 7L, 40L, 400L}) {
            const QuadraticProblem problem(kBeyondTheConstraint, constrained);
            TunerOptions options = SyntheticOptions();
            options.algorithm = algorithm;
            options.evaluations = budget;
            options.local = local;
            options.polish_share = polish;
            TunerSummary summary;
            Tune(options, problem, &summary);
            const std::string what = std::string(algorithm) + ", budget " + std::to_string(budget) +
                                     (constrained ? ", constrained" : "") + (local ? ", local" : "") + ", polish " +
                                     std::to_string(polish);
            const long total = static_cast<long>(problem.evaluated().size());
            EXPECT_EQ(total, 1 + summary.global.evaluations + summary.polish.evaluations + summary.local.evaluations)
                << what;
            EXPECT_LE(total, budget) << what;
            // The global stage spends its share (none of these converges that early).
            if (budget >= 40) EXPECT_GE(total, budget / 2) << what;
            if (!local) EXPECT_FALSE(summary.local.ran()) << what;
            if (polish == 0.0) EXPECT_FALSE(summary.polish.ran()) << what;
          }
        }
      }
    }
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
  // The local stage must not push the result past a bound either.
  EXPECT_TRUE((summary.best_z.array() >= problem.LowerBounds().array()).all()) << summary.best_z.transpose();
  EXPECT_TRUE((summary.best_z.array() <= problem.UpperBounds().array()).all()) << summary.best_z.transpose();
  EXPECT_NEAR(summary.best.cost, 0.3 * 0.3 + 1.0 + 0.22 * 0.22, 1e-5);
  ExpectEveryPointInsideTheBox(problem);
}

TEST(Tuner, SameSeedSameResultInProcess) {
  const QuadraticProblem a(Eigen::Vector3d(2.5, 2.5, 0.8), true), b(Eigen::Vector3d(2.5, 2.5, 0.8), true);
  TunerOptions options = SyntheticOptions();
  options.evaluations = 300;
  TunerSummary first, second;
  Tune(options, a, &first);
  options.threads = 1;  // islands one after another
  Tune(options, b, &second);
  EXPECT_EQ(first.best_z, second.best_z);
  EXPECT_EQ(first.best.cost, second.best.cost);
  EXPECT_EQ(a.evaluated().size(), b.evaluated().size());
}

TEST(IsBetter, FeasibleFirstThenViolationThenCost) {
  Evaluation feasible_high, feasible_low, slightly_infeasible, very_infeasible;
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

// DebFitness orders any two evaluations as IsBetter does.
TEST(DebFitness, RanksAsIsBetter) {
  std::vector<Evaluation> all;
  for (const double cost : {-3.0, 0.0, 0.5, 4.0, 2000.0}) {
    for (const double g : {-0.5, 0.0, 1e-4, 0.01, 0.5, 1e6}) {
      Evaluation e;
      e.cost = cost;
      e.constraints = {g, -1.0};
      all.push_back(e);
    }
  }
  for (const Evaluation& a : all) {
    for (const Evaluation& b : all) {
      EXPECT_EQ(IsBetter(a, b), DebFitness(a) < DebFitness(b))
          << "cost " << a.cost << " g " << a.constraints[0] << " against cost " << b.cost << " g " << b.constraints[0];
    }
  }
}

// The augmented Lagrangian is continuous across the limit (Deb's rules jump there), and
// its multiplier grows while the generation's best violates the constraint.
TEST(LagrangianFitness, ContinuousAcrossTheLimitAndMultiplierFollowsViolation) {
  LagrangianFitness h(1);
  Evaluation violating;
  violating.cost = 1.0;
  violating.constraints = {0.5};
  h.Update(violating);  // lambda = 0 + 1 * 0.5, omega 1 -> 2
  ASSERT_EQ(h.multipliers().size(), 1u);
  EXPECT_DOUBLE_EQ(h.multipliers()[0], 0.5);
  Evaluation below = violating, above = violating, far_inside = violating;
  below.constraints = {-1e-9};
  above.constraints = {1e-9};
  far_inside.constraints = {-10.0};
  EXPECT_NEAR(h(below), h(above), 1e-8);
  EXPECT_LT(h(below), h(above));
  EXPECT_LT(h(above), h(violating));
  // Deep inside, the constraint adds the constant -lambda^2 / (2 omega): the cost alone ranks.
  EXPECT_DOUBLE_EQ(h(far_inside), 1.0 - 0.5 * 0.5 * 0.5 / 2.0);
  EXPECT_GT(DebFitness(above) - DebFitness(below), 1e6) << "Deb's rules jump at the limit";
  h.Update(violating);
  EXPECT_DOUBLE_EQ(h.multipliers()[0], 0.5 + 2.0 * 0.5);
}

// An exception thrown inside the local stage (a failed history write, a bad replay) must
// not cross Ceres: Tune rethrows it, with its message, after the solver has stopped.
class ThrowingInLocalStage final : public test::ForwardingProblem {
 public:
  using ForwardingProblem::ForwardingProblem;
  std::vector<Evaluation> EvaluateBatch(const std::vector<Eigen::VectorXd>& points, int threads) const override {
    // The global stage asks one point at a time; the local stage's Jacobian asks 2d + 1.
    if (points.size() > 1) throw std::runtime_error("disk full");
    return inner_.EvaluateBatch(points, threads);
  }
};

TEST(Tuner, ExceptionInTheLocalStageIsRethrownNotLost) {
  const QuadraticProblem quadratic(Eigen::Vector3d(1.0, 1.2, 0.8), /*constrained=*/false);
  const ThrowingInLocalStage problem(quadratic);
  TunerOptions options = SyntheticOptions();
  options.algorithm = "GN_CRS2_LM";  // one point at a time (pagmo islands ask batches)
  options.evaluations = 100;         // a tenth of it, 9, holds a Jacobian (7)
  TunerSummary summary;
  try {
    Tune(options, problem, &summary);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full");
  }
}

// Every algorithm offered solves the constrained problem (NLopt ones inside AUGLAG when
// they take no constraints themselves, pagmo ones by Deb's rules), with the local stage,
// evaluating only inside the box and within the total budget.
TEST(Tuner, EveryAlgorithmSolvesTheConstrainedProblem) {
  std::vector<std::string> names = {"auto"};
  for (const GlobalAlgorithm& algorithm : GlobalAlgorithms()) names.push_back(algorithm.name);
  for (const std::string& name : names) {
    const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/true);
    TunerOptions options = SyntheticOptions();
    options.algorithm = name;
    TunerSummary summary;
    Tune(options, problem, &summary);
    EXPECT_FALSE(StoppedFor(summary.global, Reason::kFailure)) << name << ": " << test::Brief(summary);
    ASSERT_EQ(summary.best_z.size(), 3) << name;
    EXPECT_TRUE(summary.best.feasible()) << name;
    // Solved: within 0.5 % of the optimal cost, and 0.05 of the optimum in each coordinate.
    EXPECT_NEAR(summary.best.cost, 2.0, 1e-2) << name << ": " << test::Brief(summary);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(summary.best_z[i], kConstrainedOptimum[i], 5e-2) << name << " " << i;
    EXPECT_LE(static_cast<long>(problem.evaluated().size()), options.evaluations) << name;
    ExpectEveryPointInsideTheBox(problem);
  }
}

// The global stage alone: every pagmo algorithm and the surrogate island get within 2 %
// of the constrained optimum's cost on their own, feasible (Deb's rules, or the
// constraint surrogates, keep them on the feasible side).
TEST(Tuner, EveryPagmoAndSurrogateAlgorithmSolvesTheConstrainedProblemAlone) {
  for (const GlobalAlgorithm& algorithm : GlobalAlgorithms()) {
    if (algorithm.library == AlgorithmLibrary::kNlopt) continue;
    const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/true);
    TunerOptions options = SyntheticOptions();
    options.algorithm = algorithm.name;
    options.local = false;
    options.polish_share = 0.0;
    TunerSummary summary;
    Tune(options, problem, &summary);
    EXPECT_TRUE(summary.best.feasible()) << algorithm.name;
    EXPECT_NEAR(summary.best.cost, 2.0, 0.04) << algorithm.name << ": " << test::Brief(summary);
    ExpectEveryPointInsideTheBox(problem);
  }
}

// The surrogate island alone: one island, no local stage.
TunerOptions SurrogateAlone(long evaluations) {
  TunerOptions options = SyntheticOptions();
  options.algorithm = "RBF_DYCORS";
  options.islands = 1;
  options.evaluations = evaluations;
  options.local = false;
  // The batch these tests' problems and seeds were chosen with (the default before 8).
  options.surrogate_batch = 2;
  return options;
}

// The surrogate island models the constraint too: once it has its design, most of its
// points are feasible though the optimum sits on the limit (17 % infeasible; with the
// constraint model ignored 69 %, with the constraint clipped at its median like the cost
// 53 %: the limit was lost when most points were feasible).
TEST(Tuner, SurrogateIslandKeepsMostPointsFeasible) {
  const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/true);
  TunerOptions options = SurrogateAlone(300);
  TunerSummary summary;
  Tune(options, problem, &summary);
  const std::vector<Eigen::VectorXd> points = problem.evaluated();
  const size_t design = 1 + 8;  // the start point, then the Latin hypercube of 2 (d + 1)
  ASSERT_GT(points.size(), design + 100);
  int infeasible = 0;
  for (size_t k = design; k < points.size(); ++k) infeasible += problem.At(points[k]).feasible() ? 0 : 1;
  const double share = static_cast<double>(infeasible) / static_cast<double>(points.size() - design);
  EXPECT_LT(share, 0.3) << infeasible << " of " << points.size() - design;
  EXPECT_NEAR(summary.best.cost, 2.0, 1e-2) << test::Brief(summary);
}

// A surrogate run that has converged (its step shrunk six times) gives way to a fresh one:
// a new Latin hypercube over the whole box, and the island's best is kept. From the third
// run on, half the design's points are crossed with the best point so far (each
// coordinate taken from it with probability 1/2).
TEST(Tuner, SurrogateIslandRestartsFromAFreshDesignCrossedWithTheBest) {
  const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/false);
  TunerOptions options = SurrogateAlone(600);
  TunerSummary summary;
  Tune(options, problem, &summary);
  ASSERT_FALSE(summary.global.terminations.empty());
  EXPECT_GT(summary.global.terminations[0].runs, 1) << test::Brief(summary);
  const std::vector<Eigen::VectorXd> points = problem.evaluated();
  const std::vector<int> sizes = problem.batch_sizes();
  const int design = 2 * (problem.dimension() + 1);
  const size_t first_run = 1 + design;  // the start point, then the first design
  ASSERT_GE(sizes.size(), 2u);
  ASSERT_EQ(sizes[1], design);
  int restarts = 0, crossed = 0, inherited = 0;
  size_t at = first_run;
  for (size_t call = 2; call < sizes.size(); at += sizes[call], ++call) {
    if (sizes[call] != design) continue;
    ++restarts;
    // Each run spent its points near its own best: a restart comes only after the models
    // had points to work with, not at once.
    EXPECT_GT(at, first_run + 20);
    // The best point before the restart: the parent of the crossed half.
    size_t parent = 0;
    for (size_t k = 1; k < at; ++k) {
      if (problem.At(points[k]).cost < problem.At(points[parent]).cost) parent = k;
    }
    const int crossing = restarts == 1 ? 0 : design / 2;  // the design's first points
    for (int k = 0; k < design; ++k) {
      for (int i = 0; i < problem.dimension(); ++i) {
        const bool same = points[at + k][i] == points[parent][i];
        if (k < crossing) {
          ++crossed, inherited += same ? 1 : 0;
        } else {
          EXPECT_FALSE(same) << "restart " << restarts << " at " << at << ", point " << k << ", coordinate " << i;
        }
      }
    }
    // The other half is a Latin hypercube's: no two of its points in one cell of a
    // coordinate.
    for (int i = 0; i < problem.dimension(); ++i) {
      std::set<int> cells;
      for (int k = design / 2; k < design; ++k) {
        const double unit =
            (points[at + k][i] - problem.LowerBounds()[i]) / (problem.UpperBounds()[i] - problem.LowerBounds()[i]);
        cells.insert(std::min(design - 1, static_cast<int>(unit * design)));
      }
      EXPECT_EQ(static_cast<int>(cells.size()), design - design / 2) << "restart at " << at << ", coordinate " << i;
    }
  }
  ASSERT_GE(restarts, 3) << "too few fresh designs after the first run";
  EXPECT_GT(inherited, crossed / 4) << inherited << " of " << crossed << " coordinates";
  EXPECT_LT(inherited, 3 * crossed / 4) << inherited << " of " << crossed << " coordinates";
  EXPECT_NEAR(summary.best.cost, 0.0, 1e-3) << test::Brief(summary);
}

// A run has converged once its step has halved Island::halvings_to_converge times (the
// screening stage's stand-in runs: 4; every other surrogate island: 6): at one budget,
// fewer halvings make more, shorter runs (on this bowl 10 against 6).
TEST(Tuner, SurrogateRunsEndAfterTheirStepHasHalvedAsOften) {
  constexpr long kBudget = 600;
  std::vector<int> runs;
  for (int halvings : {6, 4}) {
    const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/false);
    const TunerOptions options = SurrogateAlone(kBudget);
    Evaluator evaluator(problem, options);
    evaluator.BeginStage(Stage::kGlobal, kBudget);
    StageSummary summary;
    Island island;
    island.budget = kBudget;
    island.batch = options.surrogate_batch;
    island.evaluator = &evaluator;
    island.summary = &summary;
    island.halvings_to_converge = halvings;
    RunSurrogateIsland(problem, &island);
    ASSERT_FALSE(island.error);
    EXPECT_EQ(island.count, kBudget);
    runs.push_back(island.termination.runs);
  }
  EXPECT_GE(runs[1], runs[0] + 3) << runs[0] << " runs with 6 halvings, " << runs[1] << " with 4";
}

// When a run converges with less budget left than the runs so far took on average, no
// fresh run starts: the best run continues to the end, from its best point. On two bowls,
// with a seed whose last run before that ends in the shallow bowl and an earlier run in
// the deep one, the end of the budget goes to the deep bowl.
TEST(Tuner, SurrogateIslandSpendsTheEndOfItsBudgetInTheBestRun) {
  const TwoBowlProblem problem;
  TunerOptions options = SurrogateAlone(400);
  options.seed = 6;  // chosen for the premise below (of seeds 1-10 at 300 and 400, only 6 at 400 has it)
  TunerSummary summary;
  Tune(options, problem, &summary);
  ASSERT_FALSE(summary.global.terminations.empty());
  const Termination& termination = summary.global.terminations[0];
  // The island's evaluation k is the problem's point 1 + k (the tuner's start point first).
  const long from = termination.continued_from;
  const long budget = options.evaluations - 1;
  const int runs = termination.runs;
  const std::vector<Eigen::VectorXd> points = problem.evaluated();
  ASSERT_EQ(static_cast<long>(points.size()), options.evaluations);
  ASSERT_GT(from, 0);
  ASSERT_LT(from, budget);
  // The rule: less left than the mean run.
  EXPECT_LT(static_cast<double>(budget - from), static_cast<double>(from) / runs);
  // No design after it: every call from there on is one iteration's batch. The last
  // design before it began the last run.
  const std::vector<int> sizes = problem.batch_sizes();
  const int design = 2 * (problem.dimension() + 1);
  long at = -1, last_design = -1;  // island evaluations
  for (int size : sizes) {
    if (at >= from) EXPECT_LE(size, options.surrogate_batch) << "a call of " << size << " at evaluation " << at;
    if (size == design && at > 0 && at < from) last_design = at;
    at += size;
  }
  ASSERT_GT(last_design, 0);
  const auto best_of = [&](long first, long end) {
    long best = first;
    for (long k = first; k < end; ++k) {
      if (problem.At(points[1 + k]).cost < problem.At(points[1 + best]).cost) best = k;
    }
    return best;
  };
  const long kept = best_of(0, from), last = best_of(last_design, from);
  ASSERT_TRUE(problem.InDeepBowl(points[1 + kept]));
  ASSERT_FALSE(problem.InDeepBowl(points[1 + last])) << "the premise: the last run in the shallow bowl";
  // The points after it lie near the best point before it, in the deep bowl.
  const Eigen::ArrayXd width = problem.UpperBounds() - problem.LowerBounds();
  for (long k = from; k < budget; ++k) {
    EXPECT_TRUE(problem.InDeepBowl(points[1 + k])) << "evaluation " << k;
    EXPECT_LT(((points[1 + k] - points[1 + kept]).array() / width).matrix().norm(), 0.3) << "evaluation " << k;
  }
}

// The surrogate island asks for tuning.global.batch points at a time, one batch each,
// whatever the threads; the batch is part of the search (another batch, other points),
// the threads are not.
TEST(Tuner, SurrogateIslandAsksForItsBatchAtATime) {
  for (int batch : {1, 5}) {
    const QuadraticProblem a(kBeyondTheConstraint, true), b(kBeyondTheConstraint, true);
    TunerOptions options = SurrogateAlone(200);
    options.surrogate_batch = batch;
    TunerSummary first, second;
    Tune(options, a, &first);
    options.threads = 1;
    Tune(options, b, &second);
    EXPECT_EQ(first.best_z, second.best_z) << batch;
    EXPECT_EQ(a.evaluated().size(), b.evaluated().size()) << batch;
    // The start point, then the designs (8 points) and the iterations: after the first
    // design, every call is one iteration's batch (the last one perhaps cut by the budget),
    // or a restart's design.
    const std::vector<int> sizes = a.batch_sizes();
    ASSERT_GT(sizes.size(), 3u);
    EXPECT_EQ(sizes[0], 1);
    EXPECT_EQ(sizes[1], 8);
    int full = 0;
    for (size_t k = 2; k < sizes.size(); ++k) {
      EXPECT_TRUE(sizes[k] <= batch || sizes[k] == 8) << "call " << k << ": " << sizes[k];
      full += sizes[k] == batch ? 1 : 0;
    }
    EXPECT_GT(full, static_cast<int>(sizes.size()) / 2) << batch;
    EXPECT_NEAR(first.best.cost, 2.0, 2e-2) << batch << ": " << test::Brief(first);
  }
  // Batches of 2 and of 5 search differently.
  const QuadraticProblem two(kBeyondTheConstraint, true), five(kBeyondTheConstraint, true);
  TunerOptions options = SurrogateAlone(60);
  TunerSummary summary;
  Tune(options, two, &summary);
  options.surrogate_batch = 5;
  Tune(options, five, &summary);
  EXPECT_NE(two.evaluated().back(), five.evaluated().back());
}

// A problem with a stand-in (Problem::Screening) is screened first: the surrogate
// searches the stand-in on the screening share of the global budget, each of its
// evaluations counted at its cost ratio, and evaluates the best point of each of its runs
// on the problem itself as the run ends, paid for out of the same share. Island 0 then
// starts from those points and the stand-in's other leads (its design) and refines them
// to the end of its budget, without a design of its own or a restart. The stand-in here
// misranks the bowls (its shallow bowl's bottom -0.1, below the deep one's 0): the run
// that found the deep bowl is evaluated on the problem, and the result is there.
TEST(Tuner, ScreeningStageSearchesTheStandInThenIslandZeroRefinesItsLeads) {
  const TwoBowlProblem problem(/*stand_in_bottom=*/-0.1);
  TunerOptions options = SurrogateAlone(200);
  options.screening_share = 0.5;
  options.seed = 5;  // chosen for the premise below (of seeds 1-8 only 5 has a screening run in the deep bowl)
  TunerSummary summary;
  Tune(options, problem, &summary);
  const long global = options.evaluations - 1;  // after the start point
  const long screening_budget = global / 2;     // floor(0.5 * 199) = 99 evaluations' worth
  const long per_full = static_cast<long>(1.0 / TwoBowlProblem::kStandInCostRatio);
  const std::vector<Eigen::VectorXd> screened = problem.stand_in_evaluated();
  // One full evaluation per screening run that ended somewhere new (the continued best
  // run counts again when it gained).
  const long runs = summary.screen_full.evaluations;
  ASSERT_GE(runs, 2) << test::Brief(summary);
  EXPECT_EQ(summary.screen.evaluations, static_cast<long>(screened.size()));
  // The last run's full evaluation is reserved; unspent when it ended where an earlier run did.
  EXPECT_LE(summary.screen.evaluations + per_full * runs, screening_budget * per_full);
  EXPECT_GE(summary.screen.evaluations + per_full * runs, screening_budget * per_full - per_full);
  EXPECT_DOUBLE_EQ(summary.screen_cost_ratio, TwoBowlProblem::kStandInCostRatio);
  // The total: the start point, the runs' bests, the global stage on what the screening
  // left, the stand-in at a quarter each.
  const std::vector<Eigen::VectorXd> points = problem.evaluated();
  EXPECT_EQ(static_cast<long>(points.size()), 1 + runs + global - screening_budget);
  EXPECT_EQ(summary.global.evaluations, global - screening_budget);
  EXPECT_LE(static_cast<double>(points.size()) + TwoBowlProblem::kStandInCostRatio * screened.size(),
            static_cast<double>(options.evaluations));
  // Calls: the start point, one per run's best, then island 0's design (the leads not
  // yet evaluated, to 2 (d + 1) points with the runs' bests), then iterations' batches.
  const std::vector<int> sizes = problem.batch_sizes();
  const int design = 2 * (problem.dimension() + 1);
  ASSERT_GT(static_cast<long>(sizes.size()), runs + 2);
  EXPECT_EQ(sizes[0], 1);
  for (long k = 1; k <= runs; ++k) EXPECT_EQ(sizes[k], 1) << "call " << k;
  EXPECT_EQ(sizes[runs + 1], design - runs);
  for (size_t k = runs + 2; k < sizes.size(); ++k) EXPECT_LE(sizes[k], options.surrogate_batch) << "call " << k;
  // Every lead is a point the stand-in evaluated, and none is evaluated twice.
  for (long k = 1; k <= runs + design - runs; ++k) {
    EXPECT_NE(std::find(screened.begin(), screened.end(), points[k]), screened.end()) << "lead " << k;
    for (long j = 1; j < k; ++j) EXPECT_NE(points[k], points[j]) << "leads " << j << " and " << k;
  }
  size_t best = 0;
  for (size_t k = 1; k < screened.size(); ++k) {
    if (problem.StandInCost(screened[k]) < problem.StandInCost(screened[best])) best = k;
  }
  ASSERT_FALSE(problem.InDeepBowl(screened[best])) << "the stand-in prefers the shallow bowl";
  bool deep_run = false;
  for (long k = 1; k <= runs; ++k) deep_run = deep_run || problem.InDeepBowl(points[k]);
  ASSERT_TRUE(deep_run) << "the premise: a screening run ended in the deep bowl";
  EXPECT_TRUE(problem.InDeepBowl(summary.best_z));
  EXPECT_LT(summary.best.cost, 1e-3) << test::Brief(summary);
  // The result is one of the problem's own evaluations, not a screening one.
  EXPECT_NE(std::find(points.begin(), points.end(), summary.best_z), points.end());
}

// tuning.global.time_limit holds for the screening and the global stage together: the
// global stage gets what the screening stage left, not a limit of its own (with one, this
// run took twice the limit).
TEST(Tuner, TimeLimitHoldsForTheScreeningAndTheGlobalStageTogether) {
  const SlowProblem problem(std::make_unique<TwoBowlProblem>(/*stand_in_bottom=*/-0.1), std::chrono::milliseconds(10));
  TunerOptions options = SurrogateAlone(100000);  // a budget no stage spends in the limit
  options.time_limit = 0.5;
  TunerSummary summary;
  Tune(options, problem, &summary);
  ASSERT_TRUE(summary.screen.ran()) << test::Brief(summary);
  EXPECT_EQ(summary.screen.terminations.size(), 1u) << test::Brief(summary);
  EXPECT_TRUE(StoppedFor(summary.screen, Reason::kTimeLimit)) << test::Brief(summary);
  EXPECT_TRUE(StoppedFor(summary.global, Reason::kTimeLimit)) << test::Brief(summary);
  EXPECT_GE(summary.screen.wall_time, options.time_limit);
  // Past the limit the global stage makes no more than its first design's evaluations
  // (2 (d + 1) points, one batch, 10 ms): a bound far below a second half-second.
  EXPECT_LT(summary.screen.wall_time + summary.global.wall_time, options.time_limit + 0.2)
      << "screening " << summary.screen.wall_time << " s, global " << summary.global.wall_time << " s";
}

// No screening stage with a share of 0, for a problem without a stand-in, or when island
// 0 is not a surrogate island: the stand-in is never asked.
TEST(Tuner, NoScreeningStageWithoutAStandInAShareOrASurrogateIsland) {
  {
    const QuadraticProblem problem(kBeyondTheConstraint, true);
    TunerOptions options = SurrogateAlone(100);
    TunerSummary summary;
    Tune(options, problem, &summary);
    EXPECT_FALSE(summary.screen.ran());
    EXPECT_EQ(problem.evaluated().size(), 100u);
  }
  for (const char* algorithm : {"RBF_DYCORS", "PAGMO_CMAES", "GN_CRS2_LM"}) {
    const TwoBowlProblem problem(0.45);
    TunerOptions options = SurrogateAlone(100);
    options.algorithm = algorithm;
    options.screening_share = std::string(algorithm) == "RBF_DYCORS" ? 0.0 : 0.5;
    TunerSummary summary;
    Tune(options, problem, &summary);
    EXPECT_FALSE(summary.screen.ran()) << algorithm;
    EXPECT_TRUE(problem.stand_in_evaluated().empty()) << algorithm;
    EXPECT_EQ(problem.evaluated().size(), 100u) << algorithm;
  }
}

// With a screening stage too, the same seed gives the same result on 1 or 2 threads.
TEST(Tuner, ScreenedSearchIsReproducibleWhateverTheThreads) {
  const TwoBowlProblem a(0.45), b(0.45);
  TunerOptions options = SyntheticOptions();
  options.evaluations = 300;
  TunerSummary first, second;
  Tune(options, a, &first);
  options.threads = 1;
  Tune(options, b, &second);
  ASSERT_TRUE(first.screen.ran());
  EXPECT_EQ(first.best_z, second.best_z);
  EXPECT_EQ(first.best.cost, second.best.cost);
  EXPECT_EQ(a.stand_in_evaluated(), b.stand_in_evaluated());  // one island: in order
  EXPECT_EQ(a.evaluated().size(), b.evaluated().size());      // two islands at once: any order
}

// Same seed, same result, for every pagmo algorithm, the surrogate island and auto, on 1
// or 2 threads.
TEST(Tuner, PagmoAndSurrogateIslandsAreReproducibleWhateverTheThreads) {
  for (const char* name :
       {"auto", "PAGMO_CMAES", "PAGMO_CMAES_IPOP", "PAGMO_CMAES_IPOP_AL", "PAGMO_SADE", "RBF_DYCORS"}) {
    const QuadraticProblem a(kBeyondTheConstraint, true), b(kBeyondTheConstraint, true);
    TunerOptions options = SyntheticOptions();
    options.algorithm = name;
    options.evaluations = 500;
    TunerSummary first, second;
    Tune(options, a, &first);
    options.threads = 1;
    Tune(options, b, &second);
    EXPECT_EQ(first.best_z, second.best_z) << name;
    EXPECT_EQ(first.best.cost, second.best.cost) << name;
    EXPECT_EQ(a.evaluated().size(), b.evaluated().size()) << name;
  }
}

TEST(Tuner, UnknownAlgorithmIsAProgrammersError) {
  const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/false);
  TunerOptions options = SyntheticOptions();
  options.algorithm = "GN_MLSL";
  TunerSummary summary;
  EXPECT_THROW(Tune(options, problem, &summary), std::invalid_argument);
}

// A surrogate batch of no points would loop for ever without spending the budget.
TEST(Tuner, EmptySurrogateBatchIsAProgrammersError) {
  const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/false);
  TunerOptions options = SyntheticOptions();
  options.algorithm = "RBF_DYCORS";
  options.surrogate_batch = 0;
  TunerSummary summary;
  EXPECT_THROW(Tune(options, problem, &summary), std::invalid_argument);
}

TEST(GlobalAlgorithms, OneTableForNamesAndAuto) {
  ASSERT_NE(FindGlobalAlgorithm("auto"), nullptr);
  EXPECT_STREQ(FindGlobalAlgorithm("auto")->name, "RBF_DYCORS");
  ASSERT_NE(FindGlobalAlgorithm("PAGMO_CMAES"), nullptr);
  EXPECT_EQ(FindGlobalAlgorithm("PAGMO_CMAES")->library, AlgorithmLibrary::kPagmo);
  EXPECT_EQ(FindGlobalAlgorithm("PAGMO_CMAES")->population, 20);
  EXPECT_FALSE(FindGlobalAlgorithm("PAGMO_CMAES")->restarts);
  EXPECT_TRUE(FindGlobalAlgorithm("PAGMO_CMAES_IPOP")->restarts);
  EXPECT_EQ(FindGlobalAlgorithm("PAGMO_CMAES_IPOP")->population, 0);  // CMA-ES's default
  ASSERT_NE(FindGlobalAlgorithm("LN_COBYLA"), nullptr);
  EXPECT_TRUE(FindGlobalAlgorithm("LN_COBYLA")->takes_constraints);
  EXPECT_EQ(FindGlobalAlgorithm("GN_MLSL"), nullptr);
  EXPECT_EQ(FindGlobalAlgorithm("LN_NEWUOA"), nullptr);
  EXPECT_EQ(FindGlobalAlgorithm("gn_crs2_lm"), nullptr);
  EXPECT_EQ(GlobalAlgorithmNames().find("GN_CRS2_LM, GN_ESCH, "), 0u);
  std::string names;
  for (const GlobalAlgorithm& a : GlobalAlgorithms()) names += (names.empty() ? "" : ", ") + std::string(a.name);
  EXPECT_EQ(names, GlobalAlgorithmNames());
}

// auto keeps an NLopt island beside CMA-ES; a named algorithm runs on every island.
TEST(GlobalAlgorithms, AutoPlansTheSurrogateBesideAnNloptIsland) {
  const std::vector<IslandPlan> plan = PlanIslands("auto", 2);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_STREQ(plan[0].algorithm->name, "RBF_DYCORS");
  EXPECT_STREQ(plan[1].algorithm->name, "GN_CRS2_LM");
  EXPECT_DOUBLE_EQ(plan[0].share + plan[1].share, 1.0);
  EXPECT_GT(plan[0].share, plan[1].share);
  const std::vector<IslandPlan> three = PlanIslands("auto", 3);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_STREQ(three[2].algorithm->name, "RBF_DYCORS");
  EXPECT_DOUBLE_EQ(three[0].share + three[1].share + three[2].share, 1.0);
  EXPECT_STREQ(PlanIslands("auto", 1).at(0).algorithm->name, "RBF_DYCORS");
  for (const IslandPlan& p : PlanIslands("GN_ESCH", 3)) {
    EXPECT_STREQ(p.algorithm->name, "GN_ESCH");
    EXPECT_DOUBLE_EQ(p.share, 1.0 / 3.0);
  }
  EXPECT_THROW(PlanIslands("GN_MLSL", 2), std::invalid_argument);
}

}  // namespace
}  // namespace tstune
