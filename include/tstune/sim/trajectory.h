// The recorded outcome of one closed-loop run, one column per recorded instant (the
// controller's sample grid). Matrices are n x capacity; only the first size() columns hold data.
#pragma once

#include <limits>
#include <string>

#include <Eigen/Core>

namespace tstune {

enum class SimulationStatus {
  kCompleted,           // reached the end of the scenario
  kNonFinite,           // a NaN or infinity appeared in the state
  kStateBoundExceeded,  // |q_i| or |q'_i| exceeded the scenario's state bound
  kActuatorLost,        // a fault left an actuator with no effectiveness (ideal loop unsolvable)
};
const char* SimulationStatusToString(SimulationStatus status);

struct Trajectory {
  Trajectory() = default;
  Trajectory(int dof, long capacity);

  int dof() const { return static_cast<int>(q.rows()); }
  long size() const { return size_; }
  // Appends one column of dof() rows each. Appending past the capacity given at
  // construction, or vectors of another size, is a programmer error: it aborts.
  void Append(double t, const Eigen::Ref<const Eigen::VectorXd>& q_t, const Eigen::Ref<const Eigen::VectorXd>& qd_t,
              const Eigen::Ref<const Eigen::VectorXd>& q_ref_t, const Eigen::Ref<const Eigen::VectorXd>& tau_t,
              const Eigen::Ref<const Eigen::VectorXd>& d_t, const Eigen::Ref<const Eigen::VectorXd>& d_hat_t,
              const Eigen::Ref<const Eigen::VectorXd>& s_t);

  Eigen::VectorXd time;   // [s]
  Eigen::MatrixXd q;      // joint angles [rad]
  Eigen::MatrixXd qd;     // joint rates [rad/s]
  Eigen::MatrixXd q_ref;  // reference angles [rad]
  Eigen::MatrixXd e;      // tracking error q - q_ref [rad]
  Eigen::MatrixXd tau;    // commanded torque [N m]
  Eigen::MatrixXd d;      // true lumped disturbance at torque level [N m]
  Eigen::MatrixXd d_hat;  // observer estimate [N m]
  Eigen::MatrixXd s;      // sliding variable [rad/s]

  SimulationStatus status = SimulationStatus::kCompleted;
  double failure_time = std::numeric_limits<double>::quiet_NaN();  // [s], NaN when completed
  double end_time = 0.0;                                           // the scenario's duration [s]

 private:
  long size_ = 0;
};

}  // namespace tstune
