// Which code runs the closed-loop simulations of a case: the scalar engine (one run at a
// time) or the batched engine (up to kMaxLanesPerGroup runs of one scenario in lock-step,
// one per SIMD lane; docs/performance.md, "the batched engine in the tuner"). Both compute
// with one arithmetic (tstune/model/lane_math.h), so the choice changes the speed, never
// a bit of the results. The batched engine runs on lanes what it covers (LaneCoverageGap,
// simulation_case.h) and the rest, and any run alone, on the scalar code.
#pragma once

#include <string>

namespace tstune {

enum class SimulationEngine { kScalar, kBatched };

const char* SimulationEngineToString(SimulationEngine engine);
bool StringToSimulationEngine(const std::string& name, SimulationEngine* engine);
// "\"scalar\" or \"batched\"", for a message.
std::string SimulationEngineNames();

// Why this CPU cannot run the batched engine, or "" when it can. Its lanes give one result
// on every SIMD target with fused multiply-add (AVX2 with FMA, AVX-512) and another
// without, so it runs on those targets only: a history made with it replays on any of
// them, never silently differently on another.
std::string BatchedEngineUnavailable();

// The CPUs on which this one's simulations give the same bits, whichever engine runs them:
// "fma" for every x86-64 with AVX2 and FMA or with AVX-512 (x86-64-v3 and up), else the
// SIMD target's name ("SSE4", ...). A history records it, and a resume or a replay on a CPU
// of another class is refused rather than silently different.
std::string ArithmeticClass();

// The engine a config that names none runs: batched where this CPU runs it, else scalar
// (the same bits either way; the batched engine is the faster).
SimulationEngine DefaultSimulationEngine();

}  // namespace tstune
