// A digest of a file's bytes that says whether an input changed since a run was made.
// Not a security measure: FNV-1a, 64 bits.
#pragma once

#include <string>

namespace tstune {

// 16 lowercase hex digits of FNV-1a 64 over text.
std::string DigestOf(const std::string& text);

}  // namespace tstune
