#include "tstune/sim/trajectory.h"

#include "sim/check.h"

namespace tstune {

const char* SimulationStatusToString(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::kCompleted: return "completed";
    case SimulationStatus::kNonFinite: return "non_finite";
    case SimulationStatus::kStateBoundExceeded: return "state_bound_exceeded";
    case SimulationStatus::kActuatorLost: return "actuator_lost";
  }
  return "unknown";
}

Trajectory::Trajectory(int dof, long capacity)
    : time(Eigen::VectorXd::Zero(capacity)),
      q(Eigen::MatrixXd::Zero(dof, capacity)),
      qd(Eigen::MatrixXd::Zero(dof, capacity)),
      q_ref(Eigen::MatrixXd::Zero(dof, capacity)),
      e(Eigen::MatrixXd::Zero(dof, capacity)),
      tau(Eigen::MatrixXd::Zero(dof, capacity)),
      d(Eigen::MatrixXd::Zero(dof, capacity)),
      d_hat(Eigen::MatrixXd::Zero(dof, capacity)),
      s(Eigen::MatrixXd::Zero(dof, capacity)) {}

void Trajectory::Append(double t, const Eigen::Ref<const Eigen::VectorXd>& q_t,
                        const Eigen::Ref<const Eigen::VectorXd>& qd_t, const Eigen::Ref<const Eigen::VectorXd>& q_ref_t,
                        const Eigen::Ref<const Eigen::VectorXd>& tau_t, const Eigen::Ref<const Eigen::VectorXd>& d_t,
                        const Eigen::Ref<const Eigen::VectorXd>& d_hat_t,
                        const Eigen::Ref<const Eigen::VectorXd>& s_t) {
  // Once per recorded row: two compares, against a write past the matrices' end.
  TSTUNE_CHECK(size_ < time.size());
  TSTUNE_CHECK(q_t.size() == q.rows() && qd_t.size() == q.rows() && q_ref_t.size() == q.rows() &&
               tau_t.size() == q.rows() && d_t.size() == q.rows() && d_hat_t.size() == q.rows() &&
               s_t.size() == q.rows());
  const long k = size_++;
  time[k] = t;
  q.col(k) = q_t;
  qd.col(k) = qd_t;
  q_ref.col(k) = q_ref_t;
  e.col(k) = q_t - q_ref_t;
  tau.col(k) = tau_t;
  d.col(k) = d_t;
  d_hat.col(k) = d_hat_t;
  s.col(k) = s_t;
}

}  // namespace tstune
