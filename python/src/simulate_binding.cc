// tstune.simulate: one closed-loop run of a config's base scenario, as tstune simulate
// makes it, with its trajectory as NumPy views of the run's own storage.
#include <memory>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "config_binding.h"
#include "json_python.h"
#include "tstune/io/serialization.h"
#include "tstune/sim/metrics.h"
#include "tstune/sim/simulator.h"

namespace tstune::python {
namespace {

struct Simulation {
  py::dict metrics;  // metrics.json's keys (MetricsToJson)
  std::string status;
  std::vector<std::string> joint_names;
  py::object t, q, qd, q_ref, e, tau, d, d_hat, s;  // (steps, n) views; None without a record
};

Simulation Run(const PyConfig& base, const py::handle& gains, bool record) {
  const PyConfig run = base.WithGains(gains);
  const Config& config = *run.config;
  auto trajectory = std::make_shared<Trajectory>();
  Metrics metrics;
  {
    py::gil_scoped_release release;
    *trajectory = Simulate(config.arm, config.controller, config.scenario);
    metrics = Evaluate(*trajectory, config.metrics);  // as tstune simulate evaluates it
  }
  Simulation out;
  out.metrics = PythonFromJson(MetricsToJson(metrics));
  out.status = SimulationStatusToString(metrics.status);
  for (const JointInfo& j : config.arm->Joints()) out.joint_names.push_back(j.name);
  py::object* columns[] = {&out.q, &out.qd, &out.q_ref, &out.e, &out.tau, &out.d, &out.d_hat, &out.s};
  if (!record) {
    for (py::object* column : columns) *column = py::none();
    out.t = py::none();
    return out;
  }
  // Matrices are n x capacity, column-major: instant k's n values are contiguous, so the
  // first size() columns are a C-ordered (size, n) array.
  const py::ssize_t steps = trajectory->size(), n = trajectory->dof();
  const std::shared_ptr<const void> owner = trajectory;
  out.t = ReadOnlyView(trajectory->time.data(), {steps}, {sizeof(double)}, owner);
  const Eigen::MatrixXd* matrices[] = {&trajectory->q,   &trajectory->qd, &trajectory->q_ref, &trajectory->e,
                                       &trajectory->tau, &trajectory->d,  &trajectory->d_hat, &trajectory->s};
  for (int i = 0; i < 8; ++i) {
    *columns[i] = ReadOnlyView(matrices[i]->data(), {steps, n},
                               {static_cast<py::ssize_t>(n * sizeof(double)), sizeof(double)}, owner);
  }
  return out;
}

}  // namespace

void BindSimulate(py::module_& m) {
  py::class_<Simulation>(m, "Simulation", R"doc(
One run: metrics (a dict, the keys of tstune simulate's metrics.json), status, and the
trajectory on the controller's sample grid as read-only NumPy arrays, views of the
run's own storage: t (steps,) [s]; q, qd, q_ref, e, tau, d, d_hat, s (steps, n) in rad,
rad/s, rad, rad, N m, N m, N m, rad/s.)doc")
      .def_readonly("metrics", &Simulation::metrics)
      .def_readonly("status", &Simulation::status)
      .def_readonly("joint_names", &Simulation::joint_names)
      .def_readonly("t", &Simulation::t)
      .def_readonly("q", &Simulation::q)
      .def_readonly("qd", &Simulation::qd)
      .def_readonly("q_ref", &Simulation::q_ref)
      .def_readonly("e", &Simulation::e)
      .def_readonly("tau", &Simulation::tau)
      .def_readonly("d", &Simulation::d)
      .def_readonly("d_hat", &Simulation::d_hat)
      .def_readonly("s", &Simulation::s)
      .def("__repr__", [](const Simulation& s) {
        return "<tstune.Simulation " + s.status + ", iae_total " + std::string(py::repr(s.metrics["iae_total"])) + ">";
      });
  m.def("simulate", &Run, py::arg("config"), py::arg("gains") = py::none(), py::arg("record") = true,
        R"doc(Simulates the config's base scenario, as tstune simulate does (the same numbers to
the last bit). gains: None (the config's), a tstune.Gains, a dict of gains by name, or a
gains file's path. record=False keeps only the metrics. The GIL is released while it runs.)doc");
}

}  // namespace tstune::python
