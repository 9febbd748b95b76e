// The XML, the numbers and the tree of a URDF, checked before urdfdom reads it: urdfdom
// refuses a malformed number or a NaN without naming the link or joint, reads some as
// zero, and builds a cycle among the links into shared pointers that are never freed.
#pragma once

#include <string>

#include "model/urdf_errors.h"

namespace tstune {

// Throws (through errors) for malformed XML, a document without <robot>, or a number the
// model uses that does not parse or is not finite: in a joint's <origin>, <axis>, <limit>,
// <mimic>, <dynamics>, or in a link's <inertial>; and for links that are not a tree (a link
// that is the child of two joints, or joints whose parents lead round in a cycle).
void PrecheckUrdf(const std::string& text, const UrdfErrors& errors);

}  // namespace tstune
