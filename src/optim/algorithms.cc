#include "tstune/optim/algorithms.h"

#include <nlopt.h>

#include <stdexcept>

namespace tstune {

namespace {

GlobalAlgorithm Nlopt(const char* name, nlopt_algorithm algorithm, bool takes_constraints) {
  GlobalAlgorithm a{name, AlgorithmLibrary::kNlopt};
  a.nlopt = algorithm;
  a.takes_constraints = takes_constraints;
  return a;
}

GlobalAlgorithm Pagmo(const char* name, PagmoAlgorithm algorithm, int population, bool restarts, double step = 0.5,
                      bool lagrangian = false) {
  GlobalAlgorithm a{name, AlgorithmLibrary::kPagmo};
  a.lagrangian = lagrangian;
  a.pagmo = algorithm;
  a.population = population;
  a.restarts = restarts;
  a.step = step;
  return a;
}

constexpr const char* kAutoGlobal = "RBF_DYCORS";
constexpr const char* kAutoNlopt = "GN_CRS2_LM";
constexpr double kAutoNloptShare = 0.05;

}  // namespace

const std::vector<GlobalAlgorithm>& GlobalAlgorithms() {
  // NLopt: derivative-free (the cost has no gradient), bound-respecting, and needing no
  // local optimizer of their own (NLopt 2.7.1 crashes in AUGLAG and MLSL without one;
  // NEWUOA ignores bounds; AGS is not in Debian's C build). pagmo2: CMA-ES (pop 20, as
  // measured in issue 11; with IPOP restarts) and self-adaptive DE. (Generational PSO,
  // pso_gen, missed the synthetic constrained optimum by 1.6 % with 1871 evaluations.)
  static const std::vector<GlobalAlgorithm> table = {
      Nlopt("GN_CRS2_LM", NLOPT_GN_CRS2_LM, false),
      Nlopt("GN_ESCH", NLOPT_GN_ESCH, false),
      Nlopt("GN_ISRES", NLOPT_GN_ISRES, true),
      Nlopt("GN_DIRECT", NLOPT_GN_DIRECT, false),
      Nlopt("GN_DIRECT_L", NLOPT_GN_DIRECT_L, false),
      Nlopt("GN_DIRECT_L_RAND", NLOPT_GN_DIRECT_L_RAND, false),
      Nlopt("GN_ORIG_DIRECT", NLOPT_GN_ORIG_DIRECT, true),
      Nlopt("GN_ORIG_DIRECT_L", NLOPT_GN_ORIG_DIRECT_L, true),
      Nlopt("LN_COBYLA", NLOPT_LN_COBYLA, true),
      Nlopt("LN_BOBYQA", NLOPT_LN_BOBYQA, false),
      Nlopt("LN_SBPLX", NLOPT_LN_SBPLX, false),
      Nlopt("LN_NELDERMEAD", NLOPT_LN_NELDERMEAD, false),
      Nlopt("LN_PRAXIS", NLOPT_LN_PRAXIS, false),
      Pagmo("PAGMO_CMAES", PagmoAlgorithm::kCmaes, 20, false),
      // IPOP: CMA-ES's own population to begin with (11 for 14 gains), doubled at each restart,
      // and a smaller first step than pagmo's half box.
      Pagmo("PAGMO_CMAES_IPOP", PagmoAlgorithm::kCmaes, 0, true, 0.3),
      // The same with an augmented Lagrangian for the constraints instead of Deb's rules.
      Pagmo("PAGMO_CMAES_IPOP_AL", PagmoAlgorithm::kCmaes, 0, true, 0.3, true),
      Pagmo("PAGMO_SADE", PagmoAlgorithm::kSade, 20, false),
      // Cubic RBF surrogates of the cost and constraints, DYCORS candidates, restarts
      // (surrogate_island.cc).
      GlobalAlgorithm{"RBF_DYCORS", AlgorithmLibrary::kSurrogate},
  };
  return table;
}

const GlobalAlgorithm* FindGlobalAlgorithm(const std::string& name) {
  const std::string wanted = name == "auto" ? kAutoGlobal : name;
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

std::vector<IslandPlan> PlanIslands(const std::string& name, int islands) {
  if (islands < 1) throw std::invalid_argument("PlanIslands: islands must be >= 1");
  const GlobalAlgorithm* named = FindGlobalAlgorithm(name);
  if (!named) throw std::invalid_argument("Tune: unknown global algorithm \"" + name + "\"");
  std::vector<IslandPlan> plan;
  if (name != "auto" || islands == 1) {
    for (int i = 0; i < islands; ++i) plan.push_back({named, 1.0 / islands});
    return plan;
  }
  const double surrogate_share = (1.0 - kAutoNloptShare) / (islands - 1);
  for (int i = 0; i < islands; ++i) {
    plan.push_back(i == 1 ? IslandPlan{FindGlobalAlgorithm(kAutoNlopt), kAutoNloptShare}
                          : IslandPlan{named, surrogate_share});
  }
  return plan;
}

}  // namespace tstune
