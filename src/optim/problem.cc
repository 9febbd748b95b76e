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

RecordFields Problem::Describe(const Eigen::VectorXd& /*z*/, const Evaluation& e) const {
  RecordFields fields;
  fields.numbers["cost"] = e.cost;
  fields.lists["constraints"] = e.constraints;
  fields.lists["residuals"] = e.residuals;
  if (!e.smooth_residuals.empty()) {
    fields.lists["smooth_residuals"] = e.smooth_residuals;
    fields.lists["smooth_constraints"] = e.smooth_constraints;
  }
  return fields;
}

Evaluation Problem::Restore(const RecordFields& record) const {
  Evaluation e;
  e.cost = record.Number("cost");
  e.constraints = record.List("constraints");
  e.residuals = record.List("residuals");
  if (record.Has("smooth_residuals")) {
    e.smooth_residuals = record.List("smooth_residuals");
    e.smooth_constraints = record.List("smooth_constraints");
  }
  return e;
}

}  // namespace tstune
