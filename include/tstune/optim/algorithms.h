// The global stage's algorithms, in one table: the config's name, the library that runs
// it (NLopt or pagmo2), and what it needs. NLopt algorithms that do not take nonlinear
// constraints themselves run inside AUGLAG when the problem has constraints; pagmo2's
// population algorithms rank points by Deb's feasibility rules (src/optim/deb_fitness.h)
// or by an augmented Lagrangian (src/optim/lagrangian_fitness.h).
// "auto" is not an algorithm but a plan of islands (PlanIslands).
#pragma once

#include <string>
#include <vector>

namespace tstune {

enum class AlgorithmLibrary { kNlopt, kPagmo, kSurrogate };  // kSurrogate: our own (surrogate_island.cc)
enum class PagmoAlgorithm { kNone, kCmaes, kSade };

struct GlobalAlgorithm {
  const char* name;  // as in the config: "GN_CRS2_LM", "PAGMO_CMAES"
  AlgorithmLibrary library;
  int nlopt = 0;                   // NLopt: an nlopt_algorithm (int here: NLopt's header stays in the layer)
  bool takes_constraints = false;  // NLopt: handles g_i <= 0 itself
  PagmoAlgorithm pagmo = PagmoAlgorithm::kNone;
  // pagmo: points per generation (one batch of evaluations); 0: CMA-ES's own default,
  // 4 + floor(3 ln n) for n coordinates.
  int population = 0;
  bool restarts = false;    // pagmo CMA-ES: IPOP restarts (population doubled) when it converges or stagnates
  double step = 0.5;        // pagmo CMA-ES: initial step size sigma0, as a fraction of each box width
  bool lagrangian = false;  // pagmo: rank by an augmented Lagrangian instead of Deb's rules
};

// Every supported algorithm, in the order error messages list them.
const std::vector<GlobalAlgorithm>& GlobalAlgorithms();
// The entry for a name ("auto" included: its first island's algorithm), or nullptr
// (unknown, gradient-based or unsupported names).
const GlobalAlgorithm* FindGlobalAlgorithm(const std::string& name);
// The supported names, comma-separated: "GN_CRS2_LM, GN_ESCH, ...".
std::string GlobalAlgorithmNames();

// What one island runs and its share of the global stage's budget (the shares of a plan
// sum to 1).
struct IslandPlan {
  const GlobalAlgorithm* algorithm;
  double share;
};
// The islands for an algorithm name: a named algorithm on every island, equal shares.
// "auto": island 0 runs the surrogate search (RBF_DYCORS) on 19/20 of the budget, island 1
// AUGLAG(CRS2) on 1/20 (the NLopt search the design keeps), further islands RBF_DYCORS
// again, sharing that part equally; one island alone is RBF_DYCORS. Why (the best of the
// combinations measured, on paper-sampled and robust): docs/tuner.md.
// Throws std::invalid_argument for an unknown name or islands < 1.
std::vector<IslandPlan> PlanIslands(const std::string& name, int islands);

}  // namespace tstune
