// Preconditions a C++ caller can break (programmer errors, not bad input: configs are
// validated with messages in the io layer). TSTUNE_CHECK stays on in Release builds: on
// failure it prints file:line and the condition to stderr and aborts. Use it where objects
// are built, not in the step loop.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace tstune {
namespace internal {

[[noreturn]] inline void CheckFailed(const char* file, int line, const char* condition) {
  std::fprintf(stderr, "%s:%d: TSTUNE_CHECK failed: %s\n", file, line, condition);
  std::fflush(stderr);
  std::abort();
}

}  // namespace internal
}  // namespace tstune

#define TSTUNE_CHECK(condition) \
  ((condition) ? static_cast<void>(0) : ::tstune::internal::CheckFailed(__FILE__, __LINE__, #condition))
