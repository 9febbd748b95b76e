// Simulator speed: nanoseconds per RK4 step and the real-time factor of the paper's 20 s
// run at dt = 1e-4 on one core (target: >= 150x real time, i.e. the run in < 0.13 s), and
// of the bundled URDF arms' scenarios (target for configs/ur5.json: >= 20x real time).
//   build/tests/bench/simulator_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <string>

#include "sim/lane_simulation.h"
#include "sim/simulation.h"
#include "tstune/io/config.h"
#include "tstune/sim/simulator.h"

namespace tstune {
namespace {

Config PaperConfig(const std::string& mode) {
  return LoadConfig(TSTUNE_SOURCE_DIR "/configs/paper.json", "", {"scenario.mode=" + mode}, nullptr);
}

// A whole 20 s run; "x_real_time" is simulated seconds per wall second.
void BM_PaperRun(benchmark::State& state, const std::string& mode) {
  const Config config = PaperConfig(mode);
  for (auto _ : state) {
    Trajectory trajectory = Simulate(config.arm, config.controller, config.scenario);
    benchmark::DoNotOptimize(trajectory.e.data());
  }
  const double steps = static_cast<double>(config.scenario.TotalSteps());
  state.counters["x_real_time"] =
      benchmark::Counter(config.scenario.duration * state.iterations(), benchmark::Counter::kIsRate);
  // Seconds per step (printed with an SI prefix: "1.4u" is 1.4 microseconds).
  state.counters["s_per_step"] =
      benchmark::Counter(steps * state.iterations(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_PaperRun, ideal, std::string("ideal"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaperRun, sampled, std::string("sampled"))->Unit(benchmark::kMillisecond);

// The generic (dynamic-size) code path, as an n-joint arm would run it.
void BM_PaperRunDynamicSize(benchmark::State& state) {
  const Config config = PaperConfig("ideal");
  for (auto _ : state) {
    Simulation simulation(config.arm, config.controller, config.scenario);
    while (simulation.Advance(1 << 20)) {
    }
    benchmark::DoNotOptimize(simulation.trajectory().e.data());
  }
  state.counters["x_real_time"] =
      benchmark::Counter(config.scenario.duration * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PaperRunDynamicSize)->Unit(benchmark::kMillisecond);

// configs/paper-sampled.json, K gain sets (the config's, repeated) per call: the scalar
// engine K times, and the lane-batched engine once (sim/lane_simulation.h). The counter
// "simulations_per_second" compares them. The screening variants run the tuner's
// screening stand-in, one RK4 step per controller sample (dt = 1 ms).
Config PaperSampled(bool screening) {
  return LoadConfig(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json", "",
                    screening ? std::vector<std::string>{"scenario.dt=0.001"} : std::vector<std::string>{}, nullptr);
}

void PaperScalar(benchmark::State& state, bool screening) {
  const Config config = PaperSampled(screening);
  const long k = state.range(0);
  for (auto _ : state) {
    for (long i = 0; i < k; ++i) {
      Trajectory trajectory = Simulate(config.arm, config.controller, config.scenario);
      benchmark::DoNotOptimize(trajectory.e.data());
    }
  }
  state.counters["simulations_per_second"] =
      benchmark::Counter(static_cast<double>(k * state.iterations()), benchmark::Counter::kIsRate);
}

void PaperLanes(benchmark::State& state, bool screening) {
  const Config config = PaperSampled(screening);
  const std::vector<Gains> gains(state.range(0), config.controller.gains);
  const auto& arm = static_cast<const TwoLinkArm&>(*config.arm);
  for (auto _ : state) {
    std::vector<Trajectory> trajectories = SimulateLanes(arm, gains, config.controller.observer, config.scenario);
    benchmark::DoNotOptimize(trajectories.front().e.data());
  }
  state.counters["simulations_per_second"] =
      benchmark::Counter(static_cast<double>(state.range(0) * state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PaperSampledScalar(benchmark::State& state) { PaperScalar(state, false); }
void BM_PaperSampledLanes(benchmark::State& state) { PaperLanes(state, false); }
void BM_PaperScreeningScalar(benchmark::State& state) { PaperScalar(state, true); }
void BM_PaperScreeningLanes(benchmark::State& state) { PaperLanes(state, true); }
BENCHMARK(BM_PaperSampledScalar)->Arg(8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperSampledLanes)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperScreeningScalar)->Arg(8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperScreeningLanes)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

// A bundled config's base scenario, as `tstune simulate` runs it.
void BM_ConfigRun(benchmark::State& state, const std::string& name) {
  const Config config = LoadConfig(TSTUNE_SOURCE_DIR "/configs/" + name + ".json", "", {}, nullptr);
  for (auto _ : state) {
    Trajectory trajectory = Simulate(config.arm, config.controller, config.scenario);
    benchmark::DoNotOptimize(trajectory.e.data());
  }
  state.counters["x_real_time"] =
      benchmark::Counter(config.scenario.duration * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["s_per_step"] =
      benchmark::Counter(static_cast<double>(config.scenario.TotalSteps()) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_ConfigRun, planar3, std::string("planar3"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ConfigRun, ur5, std::string("ur5"))->Unit(benchmark::kMillisecond);

// The paper's arm through configs/urdf/two_link.urdf (the serial-chain code) against the
// closed form above (BM_PaperRun/sampled).
void BM_PaperRunThroughUrdf(benchmark::State& state) {
  const Config config = LoadConfig(
      TSTUNE_SOURCE_DIR "/configs/paper-sampled.json", "",
      {R"(arm={"model": "urdf", "urdf": "urdf/two_link.urdf", "root": "base_link", "tip": "tip", "gravity": [0, -9.81, 0]})"},
      nullptr);
  for (auto _ : state) {
    Trajectory trajectory = Simulate(config.arm, config.controller, config.scenario);
    benchmark::DoNotOptimize(trajectory.e.data());
  }
  state.counters["x_real_time"] =
      benchmark::Counter(config.scenario.duration * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PaperRunThroughUrdf)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tstune

BENCHMARK_MAIN();
