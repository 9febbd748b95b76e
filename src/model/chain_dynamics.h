// M(q) by the composite-rigid-body algorithm (plus the joints' armature on its diagonal), C(q, q') q' by the recursive
// Newton-Euler algorithm and G(q) from the composite inertias, for a serial chain (docs/equations.md#serial-chains).
// Every quantity of body i is in joint i's frame.
//
// The recursions run on stack arrays sized by a compile-time joint count N (2, 3, 6, 7:
// loops the compiler unrolls), or by kMaxChainJoints with the count known at run time
// (N = 0): no allocation, no state outside the call, so one model serves many threads.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "model/spatial.h"
#include "tstune/model/lane_math.h"
#include "tstune/model/serial_chain.h"

namespace tstune {

// What the recursions need of joint i and its body, precomputed from a SerialChain.
struct JointConstants {
  spatial::Transform origin;   // joint i's frame at q = 0 in frame i-1 (the root for i = 0)
  Eigen::Vector3d axis;        // unit, in joint i's frame
  Eigen::Matrix3d axis_outer;  // axis axis^T, for Rodrigues' formula
  bool prismatic = false;
  spatial::Inertia body;  // about joint i's origin, in its frame
  double armature = 0.0;  // rotor inertia at the joint [kg m^2] or [kg], on M_ii
};

struct ChainConstants {
  std::vector<JointConstants> joints;
  Eigen::Vector3d gravity;  // in the root frame [m/s^2]
};

// The recursions' constants of a chain (every body about its joint's origin).
inline ChainConstants MakeChainConstants(const SerialChain& chain) {
  ChainConstants out;
  out.gravity = chain.gravity;
  for (int i = 0; i < chain.dof(); ++i) {
    const ChainJoint& joint = chain.joints[i];
    const ChainBody& body = chain.bodies[i];
    JointConstants c;
    c.origin = {joint.origin.linear(), joint.origin.translation()};
    c.axis = joint.axis;
    c.axis_outer = joint.axis * joint.axis.transpose();
    c.prismatic = joint.type == ChainJoint::Type::kPrismatic;
    c.body = spatial::Inertia::FromCentreOfMass(body.mass, body.com, body.inertia);
    c.armature = joint.armature;
    out.joints.push_back(c);
  }
  return out;
}

// Frame i in frame i-1 at joint position q_i [rad] or [m].
inline spatial::Transform JointTransform(const JointConstants& joint, double q) {
  if (joint.prismatic) {
    return {joint.origin.rotation, joint.origin.translation + joint.origin.rotation * (q * joint.axis)};
  }
  // Rodrigues: R(a, q) = c 1 + s [a]x + (1 - c) a a^T, with the lanes' sin and cos.
  double s, c;
  lane_math::SinCos(q, &s, &c);
  const Eigen::Vector3d& a = joint.axis;
  Eigen::Matrix3d r = (1.0 - c) * joint.axis_outer;
  r.diagonal().array() += c;
  r(0, 1) -= s * a.z();
  r(1, 0) += s * a.z();
  r(0, 2) += s * a.y();
  r(2, 0) -= s * a.y();
  r(1, 2) -= s * a.x();
  r(2, 1) += s * a.x();
  return {joint.origin.rotation * r, joint.origin.translation};
}

// S^T F: the generalised force of a spatial force on joint i.
inline double Project(const JointConstants& joint, const spatial::Force& f) {
  return joint.prismatic ? joint.axis.dot(f.f) : joint.axis.dot(f.n);
}

// S q: the joint's motion at rate qd.
inline spatial::Motion JointMotion(const JointConstants& joint, double qd) {
  spatial::Motion m;
  if (joint.prismatic) {
    m.v = qd * joint.axis;
  } else {
    m.w = qd * joint.axis;
  }
  return m;
}

// N joints at compile time, or N = 0: dof() joints at run time, at most kMaxChainJoints.
template <int N, class QVector, class MassMatrix, class Vector>
void ChainDynamics(const ChainConstants& chain, const QVector& q, const QVector& qd, MassMatrix& mass,
                   Vector& coriolis_times_qd, Vector& gravity) {
  constexpr int kCapacity = N > 0 ? N : kMaxChainJoints;
  const int n = N > 0 ? N : static_cast<int>(chain.joints.size());
  const JointConstants* joint = chain.joints.data();
  std::array<spatial::Transform, kCapacity> x;  // frame i in frame i-1
  std::array<spatial::Force, kCapacity> f;      // RNEA forces, then summed towards the root
  std::array<spatial::Inertia, kCapacity> composite;

  // Forward: velocities, velocity-product accelerations (q'' = 0, no gravity), forces.
  spatial::Motion v_parent, a_parent;
  for (int i = 0; i < n; ++i) {
    x[i] = JointTransform(joint[i], q[i]);
    const spatial::Motion s_qd = JointMotion(joint[i], qd[i]);
    spatial::Motion vi = x[i].MotionToChild(v_parent);
    vi.w += s_qd.w;
    vi.v += s_qd.v;
    spatial::Motion ai = x[i].MotionToChild(a_parent);
    const spatial::Motion bias = spatial::Cross(vi, s_qd);
    ai.w += bias.w;
    ai.v += bias.v;
    const spatial::Force momentum = joint[i].body * vi;
    const spatial::Force inertial = joint[i].body * ai;
    const spatial::Force gyroscopic = spatial::Cross(vi, momentum);
    f[i] = {inertial.n + gyroscopic.n, inertial.f + gyroscopic.f};
    v_parent = vi;
    a_parent = ai;
    composite[i] = joint[i].body;
  }
  // Backward: joint forces of RNEA, composite inertias of CRBA.
  for (int i = n - 1; i >= 0; --i) {
    coriolis_times_qd[i] = Project(joint[i], f[i]);
    if (i > 0) {
      const spatial::Force to_parent = x[i].ForceToParent(f[i]);
      f[i - 1].n += to_parent.n;
      f[i - 1].f += to_parent.f;
      composite[i - 1] += x[i].InertiaToParent(composite[i]);
    }
  }
  // G_i = S_i^T Ic_i (-g_i): at rest, gravity is a base acceleration of -g, and the forces
  // beyond joint i sum to the composite inertia times it.
  Eigen::Vector3d g = chain.gravity;
  for (int i = 0; i < n; ++i) {
    g = x[i].rotation.transpose() * g;
    const spatial::Inertia& ic = composite[i];
    gravity[i] = joint[i].prismatic ? -ic.mass * joint[i].axis.dot(g) : -joint[i].axis.dot(ic.first_moment.cross(g));
  }
  // M_ij = S_j^T X* Ic_i S_i for j <= i, carried towards the root one joint at a time.
  for (int i = 0; i < n; ++i) {
    spatial::Force column = composite[i] * JointMotion(joint[i], 1.0);
    mass(i, i) = Project(joint[i], column) + joint[i].armature;
    for (int j = i; j > 0; --j) {
      column = x[j].ForceToParent(column);
      const double m = Project(joint[j - 1], column);
      mass(i, j - 1) = m;
      mass(j - 1, i) = m;
    }
  }
}

}  // namespace tstune
