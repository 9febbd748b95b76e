#include "optim/multipliers.h"

#include <algorithm>
#include <vector>

namespace tstune {
namespace {

// min |grad_f + G^T lambda| over lambda >= 0, by projected Gauss-Seidel on the normal
// equations (a few constraints; parallel ones, such as two torque limits, share the force
// instead of each taking all of it).
Eigen::VectorXd NonNegativeLeastSquares(const Eigen::MatrixXd& g, const Eigen::VectorXd& grad_f) {
  const Eigen::MatrixXd normal = g * g.transpose();
  const Eigen::VectorXd rhs = -g * grad_f;
  const int k = static_cast<int>(g.rows());
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(k);
  for (int sweep = 0; sweep < 100; ++sweep) {
    for (int a = 0; a < k; ++a) {
      const double off = normal.row(a).dot(lambda) - normal(a, a) * lambda[a];
      lambda[a] = std::max(0.0, (rhs[a] - off) / normal(a, a));
    }
  }
  return lambda;
}

Eigen::VectorXd Residuals(const LocalView& view, const Evaluation& e) {
  const std::vector<double>& r = view.Residuals(e);
  return Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
}

}  // namespace

Eigen::VectorXd FirstOrderMultipliers(const ProbedEvaluations& sweep, const LocalView& view, double cap) {
  const ProbeSet& probes = sweep.probes;
  const int d = probes.dimension();
  const int constraints = static_cast<int>(sweep.centre().constraints.size());
  const Eigen::VectorXd r0 = Residuals(view, sweep.centre());
  Eigen::VectorXd grad_f(d);
  Eigen::MatrixXd grad_g(constraints, d);
  for (int i = 0; i < d; ++i) {
    const Eigen::VectorXd rp = Residuals(view, sweep.plus(i)), rm = Residuals(view, sweep.minus(i));
    grad_f[i] = probes.Slope(i, r0.dot(rp - rm));  // d (|r|^2 / 2) / dz_i
    for (int c = 0; c < constraints; ++c) {
      grad_g(c, i) = probes.Slope(i, view.Constraint(sweep.plus(i), c) - view.Constraint(sweep.minus(i), c));
    }
  }
  // Constraints far from their limit, or whose gradient is lost in the difference noise,
  // keep lambda = 0.
  std::vector<int> near;
  for (int c = 0; c < constraints; ++c) {
    if (view.Constraint(sweep.centre(), c) >= -0.05 && grad_g.row(c).norm() > 1e-8 && grad_g.row(c).allFinite()) {
      near.push_back(c);
    }
  }
  Eigen::VectorXd multipliers = Eigen::VectorXd::Zero(constraints);
  if (near.empty() || !grad_f.allFinite()) return multipliers;
  Eigen::MatrixXd g(static_cast<Eigen::Index>(near.size()), d);
  for (size_t a = 0; a < near.size(); ++a) g.row(static_cast<Eigen::Index>(a)) = grad_g.row(near[a]);
  const Eigen::VectorXd lambda = NonNegativeLeastSquares(g, grad_f);
  for (size_t a = 0; a < near.size(); ++a) multipliers[near[a]] = std::min(lambda[static_cast<Eigen::Index>(a)], cap);
  return multipliers;
}

}  // namespace tstune
