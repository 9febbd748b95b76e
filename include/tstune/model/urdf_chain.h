// Reads the serial chain between two links of a URDF file (urdfdom, the ROS parser).
#pragma once

#include <string>

#include "tstune/model/serial_chain.h"

namespace tstune {

// The chain from link `root` to link `tip` of the URDF at `path`, gravity left at its
// default (docs/equations.md#serial-chains). Revolute and continuous (and prismatic)
// joints become the chain's joints; fixed joints fold into the neighbouring bodies and
// frames. Links hanging off the chain through moving joints that are not on it (a
// gripper's fingers) are merged into their chain body as if rigid at q = 0, and listed in
// ChainBody::merged. At most kMaxChainJoints moving joints.
//
// Throws ConfigError with one line "PATH: <joint|link> 'NAME': <rule>" (or "PATH: <rule>")
// for: a missing or unreadable file, malformed XML, a URDF urdfdom refuses (its reason in
// the line), root or tip not found, a tip not below the root, no moving joint or more than
// kMaxChainJoints, a floating or planar joint or a mimic joint on the chain, a zero axis,
// a non-finite number (origins, axes, limits, inertials), lower > upper, a mass <= 0 where
// an inertial is given, an inertia tensor that is not positive definite or breaks the
// triangle inequality, and a moving body without mass (each joint's child link, with the
// links merged into it, must carry some: M must stay positive definite).
SerialChain LoadUrdfChain(const std::string& path, const std::string& root, const std::string& tip);

}  // namespace tstune
