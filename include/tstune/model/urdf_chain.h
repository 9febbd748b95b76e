// Reads the serial chain between two links of a URDF file (urdfdom, the ROS parser).
#pragma once

#include <cstdint>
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
// links merged into it, must carry some: M must stay positive definite), a cycle among the
// links, XML nested deeper than 64 elements, a chain joint or body name with a control
// character, ',' or '"' (names become CSV columns), a path that is not a regular file, an
// empty file, a file over kMaxUrdfBytes.
SerialChain LoadUrdfChain(const std::string& path, const std::string& root, const std::string& tip);
// The same from the file's text, already read (path only names it in messages): what a
// caller that also digests or copies the bytes uses, so that all see the same file.
SerialChain LoadUrdfChainFromText(const std::string& text, const std::string& path, const std::string& root,
                                  const std::string& tip);

// The largest URDF file read [bytes] (the bundled UR5's is 5 kB).
constexpr std::uintmax_t kMaxUrdfBytes = 16u << 20;

// The bytes of the URDF file at path: a regular file, not empty, at most kMaxUrdfBytes.
// Throws ConfigError "PATH: <rule>" otherwise. LoadUrdfChain reads with it; so does a
// caller that also digests or copies the file (then LoadUrdfChainFromText).
std::string ReadUrdfText(const std::string& path);

}  // namespace tstune
