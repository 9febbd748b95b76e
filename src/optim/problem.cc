#include "tstune/optim/problem.h"

#include <algorithm>

namespace tstune {

double Evaluation::violation() const {
  double v = 0.0;
  for (double g : constraints) v += std::max(0.0, g);
  return v;
}

bool IsBetter(const Evaluation& a, const Evaluation& b) {
  if (a.feasible() != b.feasible()) return a.feasible();
  if (!a.feasible()) return a.violation() < b.violation();
  return a.cost < b.cost;
}

nlohmann::json Problem::Describe(const Eigen::VectorXd& /*z*/, const Evaluation& e) const {
  nlohmann::json j = {{"cost", e.cost}, {"constraints", e.constraints}, {"residuals", e.residuals}};
  if (!e.smooth_residuals.empty()) {
    j["smooth_residuals"] = e.smooth_residuals;
    j["smooth_constraints"] = e.smooth_constraints;
  }
  return j;
}

Evaluation Problem::Restore(const nlohmann::json& record) const {
  Evaluation e;
  e.cost = record.at("cost").get<double>();
  e.constraints = record.at("constraints").get<std::vector<double>>();
  e.residuals = record.at("residuals").get<std::vector<double>>();
  if (record.contains("smooth_residuals")) {
    e.smooth_residuals = record.at("smooth_residuals").get<std::vector<double>>();
    e.smooth_constraints = record.at("smooth_constraints").get<std::vector<double>>();
  }
  return e;
}

}  // namespace tstune
