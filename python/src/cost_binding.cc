// tstune.Cost: the tuning cost of a config (tstune/tuning/tuning_cost.h) as a function of
// the tuner's coordinates x (log10 of the gains searched on a log scale), for scipy or a
// user's own optimizer: exactly the cost tstune tune minimises.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "cli/cli_common.h"
#include "config_binding.h"
#include "tstune/io/tuning_config.h"
#include "tstune/tuning/tuning_cost.h"

namespace tstune::python {
namespace {

struct CostValue {
  double cost = 0.0;
  bool feasible = true;
  py::array_t<double> constraints;     // g_i <= 0 is satisfied
  py::dict terms;                      // normalised terms, mean over scenarios
  py::array_t<double> scenario_costs;  // J_s
  int failures = 0, nonconverged = 0;
};

struct CostBatch {
  py::array_t<double> cost;         // (k,)
  py::array_t<bool> feasible;       // (k,)
  py::array_t<double> constraints;  // (k, m)
  py::array_t<double> terms;        // (k, 5), CostTermNames() order
  py::array_t<int> failures;        // (k,)
};

int CheckedThreads(int threads) {
  CheckThreads(threads);
  return cli::ResolveThreads(threads);
}

class PyCost {
 public:
  PyCost(const PyConfig& config, int threads) : config_(config), threads_(CheckedThreads(threads)) {
    const Config& c = *config_.config;
    settings_ = ParseTuningSettings(c);
    py::gil_scoped_release release;
    CheckNormalizer(c, settings_);
    const ParameterSpace space(settings_.parameters, c.controller.gains);
    cost_ = std::make_unique<TuningCost>(c.arm, c.controller, c.scenarios, c.metrics, settings_.cost,
                                         settings_.constraints, space, threads_, nullptr, c.engine);
  }

  const TuningCost& cost() const { return *cost_; }
  int dimension() const { return cost_->space().dimension(); }

  std::vector<CostEvaluation> Evaluate(const std::vector<Eigen::VectorXd>& points) const {
    py::gil_scoped_release release;
    return cost_->EvaluateCosts(points, threads_);
  }
  Eigen::VectorXd Point(const py::handle& x, const std::string& field) const {
    Eigen::VectorXd z = VectorFromPython(x, field);
    cost_->space().CheckPoint(field, z);
    return z;
  }

 private:
  PyConfig config_;
  int threads_;
  TuningSettings settings_;
  std::unique_ptr<TuningCost> cost_;
};

CostValue ToValue(const CostEvaluation& e) {
  CostValue v;
  v.cost = e.cost;
  v.feasible = e.feasible();
  v.constraints = ToArray(e.constraints);
  for (int k = 0; k < kNumCostTerms; ++k) v.terms[CostTermNames()[k]] = e.terms[k];
  v.scenario_costs = ToArray(e.scenario_costs);
  v.failures = e.failures;
  v.nonconverged = e.nonconverged;
  return v;
}

CostBatch Batch(const PyCost& cost, const py::handle& points) {
  const Eigen::MatrixXd X = MatrixFromPython(points, "X");
  if (X.rows() > 0 && X.cols() != cost.dimension()) {
    throw ConfigError("X: must have " + std::to_string(cost.dimension()) + " columns (one per tuned gain), got " +
                      std::to_string(X.cols()));
  }
  std::vector<Eigen::VectorXd> z;
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    z.push_back(X.row(i).transpose());
    cost.cost().space().CheckPoint("X[" + std::to_string(i) + "]", z.back());
  }
  const std::vector<CostEvaluation> e = cost.Evaluate(z);
  const py::ssize_t k = X.rows(), m = cost.cost().num_constraints();
  CostBatch b{py::array_t<double>(k), py::array_t<bool>(k), py::array_t<double>({k, m}),
              py::array_t<double>({k, static_cast<py::ssize_t>(kNumCostTerms)}), py::array_t<int>(k)};
  auto c = b.cost.mutable_unchecked<1>();
  auto f = b.feasible.mutable_unchecked<1>();
  auto g = b.constraints.mutable_unchecked<2>();
  auto t = b.terms.mutable_unchecked<2>();
  auto n = b.failures.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < k; ++i) {
    c(i) = e[i].cost;
    f(i) = e[i].feasible();
    for (py::ssize_t j = 0; j < m; ++j) g(i, j) = e[i].constraints[j];
    for (int j = 0; j < kNumCostTerms; ++j) t(i, j) = e[i].terms[j];
    n(i) = e[i].failures;
  }
  return b;
}

}  // namespace

void BindCost(py::module_& m) {
  py::class_<CostValue>(m, "CostValue",
                        "The cost at one point: cost, feasible, constraints (g <= 0 holds), terms, "
                        "scenario_costs, failures, nonconverged.")
      .def_readonly("cost", &CostValue::cost)
      .def_readonly("feasible", &CostValue::feasible)
      .def_readonly("constraints", &CostValue::constraints)
      .def_readonly("terms", &CostValue::terms)
      .def_readonly("scenario_costs", &CostValue::scenario_costs)
      .def_readonly("failures", &CostValue::failures)
      .def_readonly("nonconverged", &CostValue::nonconverged)
      .def("__float__", [](const CostValue& v) { return v.cost; })
      .def("__repr__", [](const CostValue& v) {
        return "<tstune.CostValue " + std::string(py::repr(py::float_(v.cost))) +
               (v.feasible ? ", feasible>" : ", infeasible>");
      });
  py::class_<CostBatch>(m, "CostBatch",
                        "The cost at k points: cost (k,), feasible (k,), constraints (k, m), terms "
                        "(k, 5) in Cost.term_names order, failures (k,).")
      .def_readonly("cost", &CostBatch::cost)
      .def_readonly("feasible", &CostBatch::feasible)
      .def_readonly("constraints", &CostBatch::constraints)
      .def_readonly("terms", &CostBatch::terms)
      .def_readonly("failures", &CostBatch::failures);
  py::class_<PyCost>(m, "Cost", R"doc(
The tuning cost of a config, exactly as tstune tune minimises it: normalised by the
config's own gains (its baseline, run once here), over every scenario of its set, with
its constraints. x is the tuner's point: one value per tuned gain (names), log10 of the
gain where its scale is "log"; a point outside bounds is clamped into them. Simulations
run on `threads` threads (0: one per core) with the GIL released.)doc")
      .def(py::init<const PyConfig&, int>(), py::arg("config"), py::arg("threads") = 0)
      .def_property_readonly("names",
                             [](const PyCost& c) {
                               std::vector<std::string> names;
                               for (const TunedParameter& p : c.cost().space().parameters()) names.push_back(p.name);
                               return names;
                             })
      .def_property_readonly("scales",
                             [](const PyCost& c) {
                               std::vector<std::string> scales;
                               for (const TunedParameter& p : c.cost().space().parameters())
                                 scales.push_back(p.scale == ParameterScale::kLog ? "log" : "linear");
                               return scales;
                             })
      .def_property_readonly("dim", &PyCost::dimension)
      .def_property_readonly("lower", [](const PyCost& c) { return ToArray(c.cost().LowerBounds()); })
      .def_property_readonly("upper", [](const PyCost& c) { return ToArray(c.cost().UpperBounds()); })
      .def_property_readonly(
          "bounds",
          [](const PyCost& c) {
            std::vector<std::pair<double, double>> bounds;
            const Eigen::VectorXd lo = c.cost().LowerBounds(), hi = c.cost().UpperBounds();
            for (Eigen::Index i = 0; i < lo.size(); ++i) bounds.emplace_back(lo[i], hi[i]);
            return bounds;
          },
          "[(lower, upper), ...] per coordinate, as scipy.optimize takes them.")
      .def_property_readonly(
          "x0", [](const PyCost& c) { return ToArray(c.cost().StartPoint()); },
          "The config's own gains as a point (clamped into the bounds): the tuner's start.")
      .def_property_readonly("num_constraints", [](const PyCost& c) { return c.cost().num_constraints(); })
      .def_property_readonly_static("term_names",
                                    [](const py::object&) {
                                      std::vector<std::string> names(CostTermNames().begin(), CostTermNames().end());
                                      return names;
                                    })
      .def(
          "__call__", [](const PyCost& c, const py::handle& x) { return ToValue(c.Evaluate({c.Point(x, "x")})[0]); },
          py::arg("x"))
      .def(
          "scalar", [](const PyCost& c, const py::handle& x) { return c.Evaluate({c.Point(x, "x")})[0].cost; },
          py::arg("x"), "The cost alone, a float: what scipy.optimize.minimize takes.")
      .def("batch", &Batch, py::arg("X"), "The cost at each row of X (k, dim), in one batch over the threads.")
      .def(
          "gains", [](const PyCost& c, const py::handle& x) { return c.cost().space().ToGains(c.Point(x, "x")); },
          py::arg("x"), "The gains at x (a tstune.Gains), as the cost simulates them.")
      .def(
          "point",
          [](const PyCost& c, const Gains& gains) {
            if (gains.law() != c.cost().space().base().law()) {
              throw ConfigError(std::string("gains: are the ") + ControlLawToString(gains.law()) +
                                " law's; this cost tunes the " + ControlLawToString(c.cost().space().base().law()) +
                                " law's");
            }
            return ToArray(c.cost().space().FromGains(gains));
          },
          py::arg("gains"), "The point of gains (clamped into the bounds).");
}

}  // namespace tstune::python
