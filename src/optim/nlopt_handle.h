// An owning handle for an nlopt_opt, whose setters check NLopt's result: a failing
// nlopt_set_* is a programmer's error here (bad dimensions, a bad algorithm), reported as
// std::runtime_error naming the call.
#pragma once

#include <nlopt.h>

#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace tstune {

inline void CheckNlopt(nlopt_result result, const char* call) {
  if (result < 0) throw std::runtime_error(std::string(call) + " failed: " + nlopt_result_to_string(result));
}

class NloptHandle {
 public:
  NloptHandle(nlopt_algorithm algorithm, unsigned dimension) : opt_(nlopt_create(algorithm, dimension)) {
    if (!opt_) {
      throw std::runtime_error(std::string("nlopt_create(") + nlopt_algorithm_name(algorithm) + ") failed");
    }
  }
  ~NloptHandle() { nlopt_destroy(opt_); }
  NloptHandle(const NloptHandle&) = delete;
  NloptHandle& operator=(const NloptHandle&) = delete;

  nlopt_opt get() const { return opt_; }

  void SetBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
    CheckNlopt(nlopt_set_lower_bounds(opt_, lower.data()), "nlopt_set_lower_bounds");
    CheckNlopt(nlopt_set_upper_bounds(opt_, upper.data()), "nlopt_set_upper_bounds");
  }
  void SetMaxEval(long evaluations) {
    CheckNlopt(nlopt_set_maxeval(opt_, static_cast<int>(evaluations)), "nlopt_set_maxeval");
  }
  // The initial step of derivative-free local algorithms, per coordinate.
  void SetInitialStep(const Eigen::VectorXd& step) {
    CheckNlopt(nlopt_set_initial_step(opt_, step.data()), "nlopt_set_initial_step");
  }
  void SetMaxTime(double seconds) { CheckNlopt(nlopt_set_maxtime(opt_, seconds), "nlopt_set_maxtime"); }
  void SetFtolRel(double tolerance) { CheckNlopt(nlopt_set_ftol_rel(opt_, tolerance), "nlopt_set_ftol_rel"); }
  // NLopt copies the local optimizer: `local` may go after this call.
  void SetLocalOptimizer(const NloptHandle& local) {
    CheckNlopt(nlopt_set_local_optimizer(opt_, local.opt_), "nlopt_set_local_optimizer");
  }
  void SetMinObjective(nlopt_func f, void* data) {
    CheckNlopt(nlopt_set_min_objective(opt_, f, data), "nlopt_set_min_objective");
  }
  void AddInequalityConstraint(nlopt_func g, void* data) {
    CheckNlopt(nlopt_add_inequality_constraint(opt_, g, data, 0.0), "nlopt_add_inequality_constraint");
  }
  // Asks a running nlopt_optimize to stop (from inside a callback).
  void ForceStop() const { nlopt_force_stop(opt_); }

 private:
  nlopt_opt opt_;
};

}  // namespace tstune
