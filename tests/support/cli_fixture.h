// The one subprocess harness of the tests: processes started with posix_spawn (an argv,
// no shell unless asked for), stdout and stderr to files, exit code or signal collected;
// and CliTest, a fixture for tests that run the tstune executable: a fresh temporary
// directory per test, and the checks every bad invocation must pass (exit 2, one line on
// stderr, no output left behind).
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace tstune {

namespace fs = std::filesystem;

inline std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

inline void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

inline std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct Result {
  int exit_code = -1;     // -1 unless the process exited normally
  bool signaled = false;  // ended by a signal
  int signal = 0;
  std::string out, err;
  int ErrLines() const {
    int lines = 0;
    for (char c : err) lines += c == '\n';
    return lines;
  }
};

// Starts argv[0] (looked up in PATH when it has no '/') with argv, in directory cwd (empty:
// this one), stdout and stderr to the files out and err. Returns the pid, or -1.
inline pid_t StartProcess(const std::vector<std::string>& argv, const fs::path& cwd, const fs::path& out,
                          const fs::path& err) {
  if (argv.empty()) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // Output paths first: relative ones are relative to the caller's directory, not cwd.
  const std::string out_path = fs::absolute(out).string(), err_path = fs::absolute(err).string();
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
  std::vector<std::string> copy = argv;
  std::vector<char*> pointers;
  for (std::string& a : copy) pointers.push_back(a.data());
  pointers.push_back(nullptr);
  pid_t pid = -1;
  const int error = posix_spawnp(&pid, copy[0].c_str(), &actions, nullptr, pointers.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return error == 0 ? pid : -1;
}

// Waits for a process StartProcess started and collects its outcome and output files.
inline Result WaitProcess(pid_t pid, const fs::path& out, const fs::path& err) {
  Result r;
  int status = 0;
  if (pid > 0 && waitpid(pid, &status, 0) == pid) {
    if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) {
      r.signaled = true;
      r.signal = WTERMSIG(status);
    }
  }
  r.out = ReadFile(out);
  r.err = ReadFile(err);
  return r;
}

// Runs argv to completion (see StartProcess).
inline Result RunProcess(const std::vector<std::string>& argv, const fs::path& cwd, const fs::path& out,
                         const fs::path& err) {
  return WaitProcess(StartProcess(argv, cwd, out, err), out, err);
}

// Each test runs the binary in its own fresh temporary directory.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "tstune_cli_XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  // Runs tstune with the arguments in the test's directory. arguments is shell words (use
  // Quote); environment: a "NAME=value " prefix. Through /bin/sh, for those two only.
  Result Run(const std::string& arguments, const std::string& environment = "") {
    return RunProcess({"/bin/sh", "-c", environment + Quote(TSTUNE_BINARY) + " " + arguments}, dir_,
                      dir_ / "stdout.txt", dir_ / "stderr.txt");
  }
  // Runs tstune with an argv (no shell) in the test's directory.
  Result Run(const std::vector<std::string>& arguments) {
    std::vector<std::string> argv = {TSTUNE_BINARY};
    argv.insert(argv.end(), arguments.begin(), arguments.end());
    return RunProcess(argv, dir_, dir_ / "stdout.txt", dir_ / "stderr.txt");
  }
  // Runs tstune with an argv in another working directory (outputs still in the test's).
  Result RunIn(const fs::path& cwd, const std::vector<std::string>& arguments) {
    std::vector<std::string> argv = {TSTUNE_BINARY};
    argv.insert(argv.end(), arguments.begin(), arguments.end());
    return RunProcess(argv, cwd, dir_ / "stdout.txt", dir_ / "stderr.txt");
  }
  // Runs another program (looked up in PATH) in the test's directory; its output goes to
  // tool_stdout.txt and tool_stderr.txt, not over tstune's.
  Result RunTool(const std::vector<std::string>& argv) {
    return RunProcess(argv, dir_, dir_ / "tool_stdout.txt", dir_ / "tool_stderr.txt");
  }

  // A bad invocation: exit 2, one line on stderr with every expected piece, no output dir.
  void ExpectBadInput(const std::string& arguments, std::initializer_list<std::string> pieces) {
    const fs::path out = dir_ / "out";
    const Result r = Run(arguments + " --out " + Quote(out.string()));
    EXPECT_EQ(r.exit_code, 2) << arguments << "\nstderr: " << r.err;
    EXPECT_EQ(r.ErrLines(), 1) << arguments << "\nstderr: " << r.err;
    for (const std::string& piece : pieces) EXPECT_THAT(r.err, ::testing::HasSubstr(piece)) << arguments;
    EXPECT_FALSE(fs::exists(out)) << arguments << ": output written despite the error";
  }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

}  // namespace tstune
