#include "tstune/sim/simulation_engine.h"

#include "tstune/enum_names.h"
#include "tstune/model/lane_math.h"

namespace tstune {
namespace {
constexpr EnumName<SimulationEngine> kEngineNames[] = {{SimulationEngine::kScalar, "scalar"},
                                                       {SimulationEngine::kBatched, "batched"}};
}  // namespace

const char* SimulationEngineToString(SimulationEngine engine) { return NameOf(kEngineNames, engine); }

bool StringToSimulationEngine(const std::string& name, SimulationEngine* engine) {
  return ValueInto(kEngineNames, name, engine);
}

std::string SimulationEngineNames() { return NamesOf(kEngineNames); }

std::string BatchedEngineUnavailable() {
  if (lane_math::TargetHasFma()) return "";
  return std::string("the batched engine needs a CPU with AVX2 and FMA, or AVX-512; this one runs ") +
         lane_math::Target() + " at best (use the scalar engine)";
}

std::string ArithmeticClass() { return lane_math::TargetHasFma() ? "fma" : lane_math::Target(); }

SimulationEngine DefaultSimulationEngine() {
  return BatchedEngineUnavailable().empty() ? SimulationEngine::kBatched : SimulationEngine::kScalar;
}

}  // namespace tstune
