// The "arm" object of a config -> the controller's nominal ArmModel: the paper's two-link
// closed form, or a serial chain read from a URDF file.
#pragma once

#include <memory>
#include <string>

#include "io/json_reader.h"
#include "tstune/model/arm_model.h"

namespace tstune {

// base_dir: the directory a relative "urdf" path is read from (the config file's; "" for
// the working directory). Throws ConfigError naming the field, or the URDF file and its
// element. A URDF arm's description (ArmToJson) is the object as read plus "urdf_digest", the digest of
// the file's bytes; an object that carries a digest must match the file.
std::shared_ptr<const ArmModel> ParseArm(JsonReader reader, const std::string& base_dir);

// UrdfPathOf (tstune/io/config.h) is defined with these.

}  // namespace tstune
