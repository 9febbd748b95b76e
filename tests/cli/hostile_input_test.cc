// Hostile input through the binary: each is exit 2 and one line naming the thing, never a
// crash (the deep file used to end in a stack overflow, exit 139) and never ignored.
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <algorithm>
#include <map>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/cli_fixture.h"
#include "tstune/sim/simulation_engine.h"

namespace tstune {
namespace {

const std::string kPaper = TSTUNE_SOURCE_DIR "/configs/paper.json";

TEST_F(CliTest, DeeplyNestedConfigIsRefused) {
  WriteFile(Path("deep.json"), std::string(100000, '[') + std::string(100000, ']'));
  ExpectBadInput("simulate deep.json", {"deep.json: nested deeper than 64 levels"});
  WriteFile(Path("check.json"), "{\"check\": " + std::string(20000, '[') + std::string(20000, ']') + "}");
  ExpectBadInput("simulate check.json", {"check.json: nested deeper"});
  WriteFile(Path("g.json"), "{\"gains\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
  ExpectBadInput("simulate " + Quote(kPaper) + " --gains g.json", {"g.json: nested deeper"});
}

TEST_F(CliTest, DuplicateKeysNumberOverflowAndDirectoriesNameTheFile) {
  WriteFile(Path("dup.json"), R"({"scenario": {"dt": -1, "dt": 0.0001}})");
  ExpectBadInput("simulate dup.json", {"dup.json: key \"dt\" appears twice"});
  WriteFile(Path("big.json"), R"({"scenario": {"dt": 1e999}})");
  ExpectBadInput("simulate big.json", {"big.json: invalid JSON", "number overflow"});
  ExpectBadInput("simulate .", {".: is a directory"});
  WriteFile(Path("null.json"), "null");
  ExpectBadInput("simulate null.json", {"null.json: must hold a JSON object"});
}

TEST_F(CliTest, CheckThresholdsMustBeFinite) {
  for (const std::string value : {"nan", "inf", "-inf"}) {
    const Result r = Run("check " + Quote(kPaper) + " --max-iae " + value);
    EXPECT_EQ(r.exit_code, 2) << value << ": " << r.err;
    EXPECT_THAT(r.err, ::testing::HasSubstr("--max-iae")) << value;
    EXPECT_THAT(r.err, ::testing::HasSubstr("must be a finite number > 0")) << value;
  }
}

}  // namespace
}  // namespace tstune

namespace tstune {
namespace {

TEST_F(CliTest, UnwritableOutputsAreIoErrorsNamingThePath) {
  WriteFile(Path("afile"), "x");
  Result r = Run("simulate " + Quote(kPaper) + " --out afile");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("afile: is a file, not a directory"));
  r = Run("check " + Quote(kPaper) + " --max-iae 1 --junit missing/dir/j.xml");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_THAT(r.err,
              ::testing::HasSubstr("missing/dir/j.xml: cannot be written: its directory missing/dir is missing"));
  EXPECT_THAT(r.out, ::testing::Not(::testing::HasSubstr("checks,"))) << "refused before the check ran";
}

// An output that is not a regular file is never replaced by one (as root, --junit
// /dev/null would have replaced the device): refused, exit 4, before any work. The
// device is one of the test's own (a copy of /dev/null's numbers, made where the test
// may: as root), never the system's, so that a regression cannot replace a real one.
TEST_F(CliTest, OutputsThatAreNotRegularFilesAreRefusedBeforeAnyWork) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0644), 0);
  fs::create_directories(dir_ / "adir");
  const bool device = ::mknod((dir_ / "device").c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0;
  std::vector<std::string> commands = {
      "check " + Quote(kPaper) + " --max-iae 1 --junit fifo",
      "compare " + Quote(kPaper) + " " + Quote(TSTUNE_SOURCE_DIR "/configs/gains/paper.json") + " --markdown adir",
      "simulate " + Quote(kPaper) + " --out fifo"};
  if (device) commands.push_back("check " + Quote(kPaper) + " --max-iae 1 --junit device");
  for (const std::string& command : commands) {
    const Result r = Run(command);
    EXPECT_EQ(r.exit_code, 4) << command << "\n" << r.err;
    EXPECT_THAT(r.err, ::testing::AnyOf(::testing::HasSubstr("is a FIFO"), ::testing::HasSubstr("is a device"),
                                        ::testing::HasSubstr("is a directory")))
        << command;
    EXPECT_EQ(r.out.find("tstune simulate:"), std::string::npos) << "nothing ran: " << command;
    EXPECT_EQ(r.out.find("checks,"), std::string::npos) << "nothing ran: " << command;
  }
  struct stat info;
  ASSERT_EQ(::lstat((dir_ / "fifo").c_str(), &info), 0);
  EXPECT_TRUE(S_ISFIFO(info.st_mode)) << "the FIFO is still a FIFO";
  if (device) {
    ASSERT_EQ(::lstat((dir_ / "device").c_str(), &info), 0);
    EXPECT_TRUE(S_ISCHR(info.st_mode)) << "the device is still a device";
  }
}

// Threads the machine cannot start (here: 1000 of them in a 6 GiB address space) were
// libgomp's "Thread creation failed" and exit 1, which check documents as a failed
// threshold: now a ResourceError, exit 5, before any simulation or output.
TEST_F(CliTest, ThreadsThatCannotStartAreAResourceErrorExitFive) {
#ifdef TSTUNE_SANITIZED
  GTEST_SKIP() << "an address-space cap leaves no room for ASan's shadow memory";
#endif
  const std::string cap = "ulimit -v 6291456; ";
  for (const std::string& command :
       {"check " + Quote(kPaper) + " --max-iae 1 --threads 1000 --junit j.xml",
        "tune " + Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json") + " --budget 3 --threads 1000 --out run"}) {
    const Result r = Run(command, cap);
    EXPECT_EQ(r.exit_code, 5) << command << "\n" << r.err;
    EXPECT_THAT(r.err, ::testing::HasSubstr("cannot start 1000 threads")) << command;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "j.xml"));
  EXPECT_FALSE(fs::exists(dir_ / "run" / "history.jsonl"));
}

TEST_F(CliTest, ReportRefusesSymlinksPlantedInARun) {
  ASSERT_EQ(Run("tune " + Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json") +
                " --budget 2 --set tuning.local.enabled=false --no-report --out run")
                .exit_code,
            0);
  WriteFile(Path("victim.txt"), "keep me");
  fs::create_directories(dir_ / "run" / "report");
  fs::create_symlink(dir_ / "victim.txt", dir_ / "run" / "report" / "errors_log.png.tmp");
  const Result r = Run("report run");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("errors_log.png.tmp: is a symbolic link"));
  EXPECT_EQ(ReadFile(dir_ / "victim.txt"), "keep me");
}

TEST_F(CliTest, DefaultRunDirectoriesAreNotFollowedThroughSymbolicLinks) {
  const std::string tune = "tune " + Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json") + " --budget 2 --no-report";
  fs::create_directories(dir_ / "elsewhere");
  // The run root planted as a link: refused before any work, nothing written through it.
  fs::create_directory_symlink(dir_ / "elsewhere", dir_ / "tuning_runs");
  Result r = Run(tune);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("tuning_runs: is a symbolic link"));
  EXPECT_EQ(r.ErrLines(), 1) << r.err;
  r = Run("compare-laws " + Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json") + " --laws elementwise --budget 2");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("tuning_runs: is a symbolic link"));
  EXPECT_TRUE(fs::is_empty(dir_ / "elsewhere"));
  // The run's own directory planted as a link.
  fs::remove(dir_ / "tuning_runs");
  fs::create_directories(dir_ / "tuning_runs");
  fs::create_directory_symlink(dir_ / "elsewhere", dir_ / "tuning_runs" / "paper-sampled");
  r = Run(tune);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("tuning_runs/paper-sampled: is a symbolic link"));
  EXPECT_TRUE(fs::is_empty(dir_ / "elsewhere"));
  // Named by the user, the same link is theirs to follow.
  r = Run(tune + " --out tuning_runs/paper-sampled");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "elsewhere" / "history.jsonl"));
}

}  // namespace
}  // namespace tstune

namespace tstune {
namespace {

TEST_F(CliTest, BudgetAndSeedMeanExactlyWhatTheySay) {
  const std::string tune = "tune " + Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json");
  ExpectBadInput(tune + " --budget 0", {"--budget = 0: must be a whole number from 1 to 1000000"});
  ExpectBadInput(tune + " --budget 99999999999999999999", {"--budget = 99999999999999999999: must be"});
  ExpectBadInput(tune + " --budget 2.5", {"--budget = 2.5"});
  ExpectBadInput(tune + " --seed -5", {"--seed = -5: must be a whole number from 0"});
  ExpectBadInput(tune + " --set tuning.global.evaluations=1000001", {"tuning.global.evaluations = 1000001"});
}

// A committed run replays to the same result without rewriting a file: its outputs carry
// the build stamp and replay counts of the session that wrote them.
TEST_F(CliTest, ReplayingACompleteRunChangesNoFile) {
  const fs::path run = dir_ / "run";
  fs::copy(TSTUNE_SOURCE_DIR "/tuning_runs/paper-sampled", run, fs::copy_options::recursive);
  std::map<std::string, std::string> before;
  for (const auto& entry : fs::recursive_directory_iterator(run)) {
    // The lock file holds the last holder's pid; git ignores it.
    if (entry.is_regular_file() && entry.path().filename() != ".lock") {
      before[entry.path().string()] = ReadFile(entry.path());
    }
  }
  const Result r = Run("tune " + Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json") + " --out run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("outputs are kept as they are"));
  for (const auto& [path, text] : before) EXPECT_EQ(ReadFile(path), text) << path << " was rewritten";
}

}  // namespace
}  // namespace tstune

namespace tstune {
namespace {

// A history copied from a run of other cost weights is refused, naming the difference,
// instead of replaying the other config's optimum under this config's name.
TEST_F(CliTest, AHistoryOfAnotherConfigIsNotReplayed) {
  const std::string tune = "tune " + Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json") +
                           " --budget 4 --set tuning.local.enabled=false --no-report";
  ASSERT_EQ(Run(tune + " --out one").exit_code, 0);
  ASSERT_EQ(Run(tune + " --set tuning.weights.iae=2 --out two").exit_code, 0);
  fs::copy_file(dir_ / "one" / "history.jsonl", dir_ / "two" / "history.jsonl", fs::copy_options::overwrite_existing);
  const std::string gains = ReadFile(dir_ / "two" / "gains.json");
  const Result r = Run("tune --resume two");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("was written for another config (tuning.weights.iae: 2.0 here, 1.0 in"));
  EXPECT_EQ(ReadFile(dir_ / "two" / "gains.json"), gains);
}

// A history whose records are another CPU class's bits (tstune/sim/simulation_engine.h)
// is refused as such, not replayed into different results.
TEST_F(CliTest, AHistoryOfAnotherArithmeticIsNotReplayed) {
  const std::string tune = "tune " + Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json") +
                           " --budget 4 --set tuning.local.enabled=false --no-report --out run";
  ASSERT_EQ(Run(tune).exit_code, 0);
  const fs::path history = dir_ / "run" / "history.jsonl";
  std::string text = ReadFile(history);
  const std::string mine = "\"arithmetic\":\"" + ArithmeticClass() + "\"";
  const std::size_t at = text.find(mine);
  ASSERT_NE(at, std::string::npos) << "the header records the arithmetic class";
  ASSERT_LT(at, text.find('\n')) << "in the header";
  text.replace(at, mine.size(), "\"arithmetic\":\"SSE4\"");
  std::ofstream(history, std::ios::binary | std::ios::trunc) << text;
  const Result r = Run("tune --resume run");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("was written on a CPU whose arithmetic gives other bits (arithmetic: \"" +
                                          ArithmeticClass() + "\" here, \"SSE4\" in the history)"));
}

// --engine chooses the code, never the result: a tune gives the same records on both
// engines, and a name that is neither is refused naming the field.
TEST_F(CliTest, EitherEngineGivesTheSameResults) {
  const std::string config = Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json");
  ExpectBadInput("tune " + config + " --engine simd --budget 4", {"engine = \"simd\": must be \"scalar\" or \"batched\""});
  if (!BatchedEngineUnavailable().empty()) GTEST_SKIP() << BatchedEngineUnavailable();
  std::map<std::string, std::string> records;
  for (const std::string engine : {"scalar", "batched"}) {
    // A batch of 8 points: groups of 4 lanes on each of the two threads.
    const Result t = Run("tune " + config + " --budget 16 --set tuning.local.enabled=false --set tuning.global.batch=8 " +
                         "--no-report --threads 2 --engine " + engine + " --out tune-" + engine);
    ASSERT_EQ(t.exit_code, 0) << t.err;
    std::string lines;  // the history's records without their wall times
    std::istringstream history(ReadFile(dir_ / ("tune-" + engine) / "history.jsonl"));
    for (std::string line; std::getline(history, line);) {
      nlohmann::json record = nlohmann::json::parse(line);
      if (record.contains("header")) continue;
      record.erase("elapsed");
      lines += record.dump() + "\n";
    }
    records[engine] = lines;
    EXPECT_EQ(nlohmann::json::parse(ReadFile(dir_ / ("tune-" + engine) / "summary.json"))["engine"], engine);
  }
  EXPECT_FALSE(records["scalar"].empty());
  EXPECT_EQ(records["scalar"], records["batched"]);
}

}  // namespace
}  // namespace tstune

namespace tstune {
namespace {

// Work with no bound up front is refused naming the limit and the key that raises it.
TEST_F(CliTest, UnboundedWorkIsRefusedNamingTheLimit) {
  const std::string paper = "simulate " + Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json");
  ExpectBadInput(paper + " --set scenario.duration=10 --set scenario.dt=1e-8",
                 {"1e+09 RK4 steps, more than limits.steps_per_run = 2e+08", "raise it"});
  ExpectBadInput(paper + " --set scenario.duration=5000 --set scenario.dt=1e-3",
                 {"scenario.duration = 5000.0: 5e+06 recorded samples, more than limits.samples_held"});
  ExpectBadInput(paper + " --set scenario.sample_rate=1e-300",
                 {"scenario.sample_rate = 1e-300: must give at least one"});
  const Result check = Run("check " + Quote(TSTUNE_SOURCE_DIR "/configs/robust.json") +
                           " --set limits.steps_per_evaluation=1e6 --max-iae 1");
  EXPECT_EQ(check.exit_code, 2);
  EXPECT_THAT(check.err, ::testing::HasSubstr(
                             "16 scenarios take 3.2e+06 RK4 steps together, more than limits.steps_per_evaluation"));
  // Raised on purpose, the same run is accepted.
  EXPECT_EQ(Run(paper + " --set scenario.duration=0.5 --set scenario.dt=1e-6 --set limits.steps_per_run=1e6").exit_code,
            0);
}

// simulate copies the tuning and check sections into metrics.json: they are validated
// even though simulate does not use them.
TEST_F(CliTest, SectionsSimulatePassesOnAreValidated) {
  const std::string paper = "simulate " + Quote(TSTUNE_SOURCE_DIR "/configs/paper.json");
  ExpectBadInput(paper + " --set tuning.weights.iae=-1", {"tuning.weights.iae"});
  ExpectBadInput(paper + " --set check.max_spred=1", {"check.max_spred"});
}

}  // namespace
}  // namespace tstune
