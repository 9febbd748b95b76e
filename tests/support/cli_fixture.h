// A fixture for tests that run the tstune executable: a fresh temporary directory per
// test, the binary run with its stdout and stderr captured, and the checks every bad
// invocation must pass (exit 2, one line on stderr, no output left behind).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>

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
  int exit_code = -1;
  std::string out, err;
  int ErrLines() const {
    int lines = 0;
    for (char c : err) lines += c == '\n';
    return lines;
  }
};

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

  // Runs tstune with the arguments in the test's directory; environment: "NAME=value " prefix.
  Result Run(const std::string& arguments, const std::string& environment = "") {
    const std::string command = "cd " + Quote(dir_.string()) + " && " + environment + Quote(TSTUNE_BINARY) + " " +
                                arguments + " >" + Quote((dir_ / "stdout.txt").string()) + " 2>" +
                                Quote((dir_ / "stderr.txt").string());
    const int status = std::system(command.c_str());
    Result r;
    if (status != -1 && WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    r.out = ReadFile(dir_ / "stdout.txt");
    r.err = ReadFile(dir_ / "stderr.txt");
    return r;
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
