// The message of the ConfigError a callable throws: what the tests of bad input compare.
#pragma once

#include <string>

#include "tstune/errors.h"

namespace tstune::test {

// "" when f throws no ConfigError (any other exception propagates and fails the test).
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace tstune::test
