// The NLopt algorithms the global stage accepts, in one table: the config's name, the
// NLopt enum value, and whether the algorithm takes nonlinear constraints itself (the
// others run inside AUGLAG when the problem has constraints).
#pragma once

#include <string>
#include <vector>

namespace tstune {

struct GlobalAlgorithm {
  const char* name;        // as in the config: "GN_CRS2_LM"
  int nlopt;               // an nlopt_algorithm (int here: NLopt's header stays in the layer)
  bool takes_constraints;  // handles g_i <= 0 itself
};

// Every supported algorithm, in the order error messages list them.
const std::vector<GlobalAlgorithm>& GlobalAlgorithms();
// The entry for a name, or nullptr (unknown, gradient-based or unsupported names).
// "auto" is CRS2 (GN_CRS2_LM; AUGLAG around it with constraints).
const GlobalAlgorithm* FindGlobalAlgorithm(const std::string& name);
// The supported names, comma-separated: "GN_CRS2_LM, GN_ESCH, ...".
std::string GlobalAlgorithmNames();

}  // namespace tstune
