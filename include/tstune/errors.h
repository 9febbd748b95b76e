// The error types of tstune, one place for all. Three kinds of failure, three mechanisms
// (README, "What tstune refuses"):
//   - bad input (a config, a gains file, a flag, a history that belongs to another run):
//     an exception below, whose message is one line naming the file or field and the rule;
//     the command line prints it and exits with code 2;
//   - a file that cannot be read or written: IoError, exit code 4;
//   - numerical trouble (a diverging simulation, NaN): a status in the result and a
//     penalty in the cost, never an exception;
//   - a programmer's error (a broken precondition of the C++ API): an assertion.
#pragma once

#include <stdexcept>
#include <string>

namespace tstune {

// Bad user input: the message is one line, ready for the user.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file or directory that cannot be read or written (a path that is a file where a
// directory must be, no permission, a full disk, a symbolic link inside a run directory):
// the user's to fix, not a bug. The message names the path and the reason (errno's text).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The machine refused a resource the work needs (threads that cannot be started, memory
// that cannot be had): not bad input, not a bug. The message says which and what to
// lower; the command line exits with code 5.
class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A recorded run does not match the problem it is replayed against (another config, or a
// build whose search differs). Bad input too: the user resumed the wrong run. The message
// says what differs; advice() says what would replay it, for the caller to word in its
// own terms (the command line names its flags and files).
class HistoryMismatch : public ConfigError {
 public:
  enum class Advice {
    kNone,
    kSameProblemAndBuild,     // the run's own problem (config) and a build whose search is the same
    kTheBuildThatWroteIt,     // only the build that wrote the history replays it
    kAfreshOrExactResiduals,  // search afresh, or fit the exact residuals in the local stage
  };
  explicit HistoryMismatch(const std::string& what, Advice advice = Advice::kNone)
      : ConfigError(what), advice_(advice) {}
  Advice advice() const { return advice_; }

 private:
  Advice advice_;
};

}  // namespace tstune
