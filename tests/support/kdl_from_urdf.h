// A KDL chain made from urdfdom's model of a URDF, the way kdl_parser makes one, without
// tstune's loader: the independent reference of chain_arm_kdl_test and dynamics_bench.
// Links hanging off the chain through fixed joints are added to their parent's segment
// with KDL's own inertia algebra; nothing else off the chain is modelled.
#pragma once

#include <string>
#include <vector>

#include <urdf_parser/urdf_parser.h>
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>

namespace tstune::test {

inline KDL::Frame KdlFrame(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  return KDL::Frame(KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w),
                    KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

// A link's inertial in the link's frame (KDL wants it about the frame's origin, with the
// rotational part about the centre of mass given in the link's axes).
inline KDL::RigidBodyInertia KdlInertia(const urdf::Link& link) {
  if (!link.inertial) return KDL::RigidBodyInertia::Zero();
  const urdf::Inertial& in = *link.inertial;
  const KDL::Frame origin = KdlFrame(in.origin);
  const KDL::RotationalInertia about_com(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz);
  // Rotate the tensor into the link's axes: KDL's frame-times-inertia on a massless body.
  const KDL::RotationalInertia rotated =
      (KDL::Frame(origin.M) * KDL::RigidBodyInertia(0.0, KDL::Vector::Zero(), about_com)).getRotationalInertia();
  return KDL::RigidBodyInertia(in.mass, origin.p, rotated);
}

// The link's inertia plus, recursively, every child through a fixed joint not in `chain_links`.
inline KDL::RigidBodyInertia KdlLinkWithFixedChildren(const urdf::ModelInterface& model, const urdf::Link& link,
                                                      const std::vector<std::string>& chain_links) {
  KDL::RigidBodyInertia total = KdlInertia(link);
  for (const urdf::JointSharedPtr& joint : link.child_joints) {
    if (joint->type != urdf::Joint::FIXED) continue;
    bool on_chain = false;
    for (const std::string& name : chain_links) on_chain = on_chain || name == joint->child_link_name;
    if (on_chain) continue;
    total = total + KdlFrame(joint->parent_to_joint_origin_transform) *
                        KdlLinkWithFixedChildren(model, *model.getLink(joint->child_link_name), chain_links);
  }
  return total;
}

// The chain from root to tip of the URDF text; an empty chain if urdfdom refuses it.
inline KDL::Chain KdlChainFromUrdf(const std::string& text, const std::string& root, const std::string& tip) {
  KDL::Chain chain;
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model) return chain;
  std::vector<urdf::JointSharedPtr> path;
  std::vector<std::string> chain_links;
  for (urdf::LinkConstSharedPtr link = model->getLink(tip); link && link->name != root;
       link = model->getLink(link->parent_joint->parent_link_name)) {
    path.insert(path.begin(), link->parent_joint);
    chain_links.push_back(link->name);
  }
  for (const urdf::JointSharedPtr& joint : path) {
    const KDL::Frame origin = KdlFrame(joint->parent_to_joint_origin_transform);
    const KDL::Vector axis = origin.M * KDL::Vector(joint->axis.x, joint->axis.y, joint->axis.z);
    KDL::Joint kdl_joint(joint->name, KDL::Joint::Fixed);
    if (joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::CONTINUOUS) {
      kdl_joint = KDL::Joint(joint->name, origin.p, axis, KDL::Joint::RotAxis);
    } else if (joint->type == urdf::Joint::PRISMATIC) {
      kdl_joint = KDL::Joint(joint->name, origin.p, axis, KDL::Joint::TransAxis);
    }
    const urdf::Link& child = *model->getLink(joint->child_link_name);
    chain.addSegment(KDL::Segment(child.name, kdl_joint, origin, KdlLinkWithFixedChildren(*model, child, chain_links)));
  }
  return chain;
}

}  // namespace tstune::test
