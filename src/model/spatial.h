// Spatial (6-D) algebra for rigid-body dynamics (Featherstone, "Rigid Body Dynamics
// Algorithms", 2008), in the 3-D pieces the algorithms need: a motion vector is (angular,
// linear) = (w, v), a force vector (moment, force) = (n, f), both about a frame's origin and
// in its coordinates. Everything is fixed-size: no allocation.
#pragma once

#include <Eigen/Core>

namespace tstune::spatial {

// Velocity (w [rad/s], v [m/s]) or acceleration of a body, at the frame's origin.
struct Motion {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
};

// Moment n [N m] about the frame's origin and force f [N].
struct Force {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
};

// m x, the motion cross product (crm).
inline Motion Cross(const Motion& m, const Motion& x) { return {m.w.cross(x.w), m.w.cross(x.v) + m.v.cross(x.w)}; }

// m x* f, the force cross product (crf).
inline Force Cross(const Motion& m, const Force& f) { return {m.w.cross(f.n) + m.v.cross(f.f), m.w.cross(f.f)}; }

// A rigid body's spatial inertia about a frame's origin: mass [kg], first moment
// h = m c [kg m] (c the centre of mass), rotational inertia about the origin [kg m^2].
struct Inertia {
  double mass = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotational = Eigen::Matrix3d::Zero();

  // From the centre of mass c [m] and the inertia about it [kg m^2].
  static Inertia FromCentreOfMass(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& about_com) {
    return {m, m * c, about_com + m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose())};
  }
  // The momentum I x of a motion x.
  Force operator*(const Motion& x) const {
    return {rotational * x.w + first_moment.cross(x.v), mass * x.v - first_moment.cross(x.w)};
  }
  Inertia& operator+=(const Inertia& other) {
    mass += other.mass;
    first_moment += other.first_moment;
    rotational += other.rotational;
    return *this;
  }
};

// A child frame in its parent: orientation R (the child's axes in parent coordinates) and
// origin p [m] (in parent coordinates).
struct Transform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  // A motion given in the parent frame, in the child frame.
  Motion MotionToChild(const Motion& x) const {
    return {rotation.transpose() * x.w, rotation.transpose() * (x.v - translation.cross(x.w))};
  }
  // A force given in the child frame, in the parent frame.
  Force ForceToParent(const Force& x) const {
    const Eigen::Vector3d f = rotation * x.f;
    return {rotation * x.n + translation.cross(f), f};
  }
  // An inertia given in the child frame, in the parent frame (about the parent's origin).
  Inertia InertiaToParent(const Inertia& x) const {
    const Eigen::Vector3d h = rotation * x.first_moment;
    const Eigen::Vector3d& p = translation;
    Inertia out;
    out.mass = x.mass;
    out.first_moment = h + x.mass * p;
    out.rotational = rotation * x.rotational * rotation.transpose();
    // Shift from the child's origin to the parent's: m (|p|^2 1 - p p^T) + 2 (h.p) 1 - p h^T - h p^T.
    out.rotational.diagonal().array() += x.mass * p.squaredNorm() + 2.0 * h.dot(p);
    out.rotational -= x.mass * p * p.transpose() + p * h.transpose() + h * p.transpose();
    return out;
  }
  // This frame followed by `child` (child given in this frame).
  Transform operator*(const Transform& child) const {
    return {rotation * child.rotation, translation + rotation * child.translation};
  }
};

}  // namespace tstune::spatial
