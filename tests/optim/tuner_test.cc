// The tuner on synthetic generic problems: it finds a known constrained optimum without
// ever leaving the box, respects its budget, stops on a bound, is reproducible for a seed
// whatever the thread count, and rethrows what the problem throws. Links only the optim
// layer.
#include "tstune/optim/tuner.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "optim/synthetic_problem.h"
#include "tstune/optim/algorithms.h"

namespace tstune {
namespace {

using test::QuadraticProblem;
using test::SyntheticOptions;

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
  EXPECT_NEAR(summary.best.cost, 2.0, 2e-3);
  EXPECT_LT(summary.best.cost, summary.initial.cost);
  EXPECT_FALSE(summary.interrupted);
  EXPECT_EQ(summary.global.termination.find("NLopt failure"), std::string::npos)
      << summary.global.termination;
  EXPECT_NE(summary.local.termination, "not run");
  EXPECT_GT(summary.local.evaluations, 0);
  // The budget is the global stage's, over all islands (AUGLAG may overrun it by one
  // evaluation per island: it evaluates its subproblem's result once more).
  EXPECT_LE(summary.global.evaluations, options.evaluations + options.islands);
  EXPECT_GT(summary.global.evaluations, options.evaluations / 2);
  ExpectEveryPointInsideTheBox(problem);
}

// The local stage's augmented Lagrangian (src/optim/local_stage.cc) carries the global stage's point,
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
      options.evaluations = budget;
      options.local = false;
      TunerSummary summary;
      Tune(options, problem, &summary);
      // NLopt's maxeval is not strict (CRS2 and AUGLAG overrun it by a few evaluations).
      EXPECT_LE(summary.global.evaluations, 1.1 * budget + 2 * options.islands)
          << "budget " << budget << (constrained ? ", constrained" : "");
      EXPECT_GE(summary.global.evaluations, options.islands);
      EXPECT_EQ(summary.local.termination, "not run");
      EXPECT_EQ(static_cast<long>(problem.evaluated().size()), 1 + summary.global.evaluations);
    }
  }
}

// Regression: with constraints an island runs AUGLAG, which spends one evaluation at x0
// and gives its inner optimiser what is left; with a share of 1 that was 0, which NLopt
// reads as "no limit" (CRS2 then ran ~1000 evaluations). An island's share of 1 is now
// its start point alone.
TEST(Tuner, TinyBudgetWithConstraintsIsRespected) {
  for (const long budget : {2L, 3L}) {
    const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/true);
    TunerOptions options = SyntheticOptions();
    options.evaluations = budget;
    options.local = false;
    TunerSummary summary;
    Tune(options, problem, &summary);
    EXPECT_LE(summary.global.evaluations, 1.1 * budget + 2 * options.islands) << "budget " << budget;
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

// An exception thrown inside the local stage (a failed history write, a bad replay) must
// not cross Ceres: Tune rethrows it, with its message, after the solver has stopped.
class ThrowingInLocalStage final : public Problem {
 public:
  explicit ThrowingInLocalStage(const QuadraticProblem& inner) : inner_(inner) {}
  Eigen::VectorXd LowerBounds() const override { return inner_.LowerBounds(); }
  Eigen::VectorXd UpperBounds() const override { return inner_.UpperBounds(); }
  Eigen::VectorXd StartPoint() const override { return inner_.StartPoint(); }
  int num_constraints() const override { return inner_.num_constraints(); }
  int num_residuals() const override { return inner_.num_residuals(); }
  std::vector<Evaluation> EvaluateBatch(const std::vector<Eigen::VectorXd>& points, int threads) const override {
    // The global stage asks one point at a time; the local stage's Jacobian asks 2d + 1.
    if (points.size() > 1) throw std::runtime_error("disk full");
    return inner_.EvaluateBatch(points, threads);
  }

 private:
  const QuadraticProblem& inner_;
};

TEST(Tuner, ExceptionInTheLocalStageIsRethrownNotLost) {
  const QuadraticProblem quadratic(Eigen::Vector3d(1.0, 1.2, 0.8), /*constrained=*/false);
  const ThrowingInLocalStage problem(quadratic);
  TunerOptions options = SyntheticOptions();
  options.evaluations = 40;
  TunerSummary summary;
  try {
    Tune(options, problem, &summary);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full");
  }
}

// Every algorithm of the table runs on the constrained problem (inside AUGLAG when it
// takes no constraints itself), evaluates only inside the box, and beats the start.
TEST(Tuner, EveryListedAlgorithmRuns) {
  for (const GlobalAlgorithm& algorithm : GlobalAlgorithms()) {
    const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/true);
    TunerOptions options = SyntheticOptions();
    options.algorithm = algorithm.name;
    options.evaluations = 200;
    options.local = false;
    TunerSummary summary;
    Tune(options, problem, &summary);
    EXPECT_EQ(summary.global.termination.find("NLopt failure"), std::string::npos)
        << algorithm.name << ": " << summary.global.termination;
    EXPECT_LT(summary.best.cost, summary.initial.cost) << algorithm.name;
    ExpectEveryPointInsideTheBox(problem);
  }
}

TEST(Tuner, UnknownAlgorithmIsAProgrammersError) {
  const QuadraticProblem problem(kBeyondTheConstraint, /*constrained=*/false);
  TunerOptions options = SyntheticOptions();
  options.algorithm = "GN_MLSL";
  TunerSummary summary;
  EXPECT_THROW(Tune(options, problem, &summary), std::invalid_argument);
}

TEST(GlobalAlgorithms, OneTableForNamesAndAuto) {
  ASSERT_NE(FindGlobalAlgorithm("auto"), nullptr);
  EXPECT_STREQ(FindGlobalAlgorithm("auto")->name, "GN_CRS2_LM");
  EXPECT_FALSE(FindGlobalAlgorithm("auto")->takes_constraints);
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

}  // namespace
}  // namespace tstune
