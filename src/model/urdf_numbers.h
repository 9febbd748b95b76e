// The XML and the numbers of a URDF, checked before urdfdom reads it: urdfdom refuses a
// malformed number or a NaN without naming the link or joint, and reads some as zero.
#pragma once

#include <string>

#include "model/urdf_errors.h"

namespace tstune {

// Throws (through errors) for malformed XML, a document without <robot>, or a number the
// model uses that does not parse or is not finite: in a joint's <origin>, <axis>, <limit>,
// <mimic>, <dynamics>, or in a link's <inertial>.
void CheckUrdfNumbers(const std::string& text, const UrdfErrors& errors);

}  // namespace tstune
