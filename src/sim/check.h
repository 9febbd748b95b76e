// Preconditions a C++ caller can break (programmer errors, not bad input: configs are
// validated with messages in the io layer). TSTUNE_CHECK stays on in Release builds: on
// failure it prints file:line and the condition to stderr and aborts. Use it where objects
// are built, not in the step loop.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace tstune {
namespace internal {

[[noreturn, gnu::cold, gnu::noinline]] inline void CheckFailed(const char* file, int line, const char* condition) {
  std::fprintf(stderr, "%s:%d: TSTUNE_CHECK failed: %s\n", file, line, condition);
  std::fflush(stderr);
  std::abort();
}

}  // namespace internal

struct Scenario;

// The preconditions of a closed-loop run of scenario on a model of dof joints, with
// fixed_size the N of SimulationT<N> (Eigen::Dynamic or dof): sizes of the initial states,
// signals, friction, faults and torque limit; positive finite dt, duration and sample
// rate; dt dividing the sample period. Aborts through TSTUNE_CHECK (scenario.cc).
void CheckRunnable(const Scenario& scenario, int dof, int fixed_size);

}  // namespace tstune

#define TSTUNE_CHECK(condition) \
  ((condition) ? static_cast<void>(0) : ::tstune::internal::CheckFailed(__FILE__, __LINE__, #condition))
