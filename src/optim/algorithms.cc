#include "tstune/optim/algorithms.h"

#include <nlopt.h>

namespace tstune {

const std::vector<GlobalAlgorithm>& GlobalAlgorithms() {
  // Derivative-free (the cost has no gradient), bound-respecting, and needing no local
  // optimizer of their own (NLopt 2.7.1 crashes in AUGLAG and MLSL without one; NEWUOA
  // ignores bounds; AGS is not in Debian's C build).
  static const std::vector<GlobalAlgorithm> table = {
      {"GN_CRS2_LM", NLOPT_GN_CRS2_LM, false},
      {"GN_ESCH", NLOPT_GN_ESCH, false},
      {"GN_ISRES", NLOPT_GN_ISRES, true},
      {"GN_DIRECT", NLOPT_GN_DIRECT, false},
      {"GN_DIRECT_L", NLOPT_GN_DIRECT_L, false},
      {"GN_DIRECT_L_RAND", NLOPT_GN_DIRECT_L_RAND, false},
      {"GN_ORIG_DIRECT", NLOPT_GN_ORIG_DIRECT, true},
      {"GN_ORIG_DIRECT_L", NLOPT_GN_ORIG_DIRECT_L, true},
      {"LN_COBYLA", NLOPT_LN_COBYLA, true},
      {"LN_BOBYQA", NLOPT_LN_BOBYQA, false},
      {"LN_SBPLX", NLOPT_LN_SBPLX, false},
      {"LN_NELDERMEAD", NLOPT_LN_NELDERMEAD, false},
      {"LN_PRAXIS", NLOPT_LN_PRAXIS, false},
  };
  return table;
}

const GlobalAlgorithm* FindGlobalAlgorithm(const std::string& name) {
  const std::string wanted = name == "auto" ? "GN_CRS2_LM" : name;
  for (const GlobalAlgorithm& a : GlobalAlgorithms()) {
    if (wanted == a.name) return &a;
  }
  return nullptr;
}

std::string GlobalAlgorithmNames() {
  std::string names;
  for (const GlobalAlgorithm& a : GlobalAlgorithms()) names += (names.empty() ? "" : ", ") + std::string(a.name);
  return names;
}

}  // namespace tstune
