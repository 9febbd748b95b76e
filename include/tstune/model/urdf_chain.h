// Reads the serial chain between two links of a URDF file (urdfdom, the ROS parser).
#pragma once

#include <string>

#include "tstune/model/serial_chain.h"

namespace tstune {

// The chain from link `root` to link `tip` of the URDF at `path`, gravity left at its
// default. Revolute and continuous (and prismatic) joints become the chain's joints; fixed
// joints fold into the neighbouring bodies and frames. Throws ConfigError with one line
// "PATH: <joint|link> 'NAME': <rule>" (or "PATH: <rule>") for: a missing or unreadable
// file, malformed XML, root or tip not found, a tip not below the root, a floating or
// planar joint or a mimic joint on the chain, a moving body without an inertial, a mass
// <= 0, an inertia tensor that is not positive definite or breaks the triangle
// inequality, a non-finite number.
SerialChain LoadUrdfChain(const std::string& path, const std::string& root, const std::string& tip);

}  // namespace tstune
