// tstune check (the CI gate), compare and report, end to end.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "support/cli_fixture.h"

namespace tstune {
namespace {

using ::testing::HasSubstr;

const std::string kPaper = TSTUNE_SOURCE_DIR "/configs/paper.json";
const std::string kPaperGains = TSTUNE_SOURCE_DIR "/configs/gains/paper.json";

// Counts the non-overlapping occurrences of needle.
int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// Whether xmllint accepts the file (run through the fixture's harness).
class GateTest : public CliTest {
 protected:
  bool WellFormedXml(const std::string& path) { return RunTool({"xmllint", "--noout", path}).exit_code == 0; }
};

TEST_F(GateTest, XmllintRejectsMalformedXml) {
  WriteFile(dir_ / "bad.xml", "<a><b></a>");
  WriteFile(dir_ / "good.xml", "<a><b/></a>");
  EXPECT_FALSE(WellFormedXml(Path("bad.xml")));
  EXPECT_TRUE(WellFormedXml(Path("good.xml"))) << "xmllint missing? " << ReadFile(dir_ / "tool_stderr.txt");
}

TEST_F(GateTest, CheckFailsTheElementwiseLawOnSpread) {
  const Result r =
      Run("check " + Quote(kPaper) + " --set controller.law=elementwise --max-spread 0.05 --junit report.xml");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  // The table: scenario, metric, value, threshold, result.
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(paper\s+sync_spread\s+0\.5\d*\s+0\.05\s+FAIL)"))) << r.out;
  EXPECT_THAT(r.out, HasSubstr("1 checks, 1 failed"));
  const std::string xml = ReadFile(dir_ / "report.xml");
  EXPECT_TRUE(WellFormedXml(Path("report.xml"))) << xml;
  EXPECT_EQ(Count(xml, "<testcase "), 1);
  EXPECT_EQ(Count(xml, "<failure "), 1);
  EXPECT_THAT(xml, HasSubstr("failures=\"1\""));
}

TEST_F(GateTest, CheckPassesThePaperLawAndWritesOneCasePerScenarioAndThreshold) {
  // Two scenarios (a list), three thresholds: six test cases, all passing.
  WriteFile(dir_ / "two.json",
            R"({"scenario_set": {"list": [{"name": "a"}, {"name": "b", "plant": {"payload_mass": 0.1}}]},
                                  "check": {"max_iae": 1.0}})");
  const Result r = Run("check two.json --max-spread 0.05 --max-torque 60 --junit out.xml");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("6 checks, 0 failed"));
  const std::string xml = ReadFile(dir_ / "out.xml");
  EXPECT_TRUE(WellFormedXml(Path("out.xml"))) << xml;
  EXPECT_EQ(Count(xml, "<testcase "), 6);
  EXPECT_EQ(Count(xml, "<failure "), 0);
  EXPECT_EQ(Count(xml, "classname=\"a\""), 3);
  EXPECT_EQ(Count(xml, "classname=\"b\""), 3);
  EXPECT_THAT(xml, HasSubstr("name=\"iae_total &lt;= 1\""));
}

TEST_F(GateTest, CheckPassesTheCommittedTunedGainsOnTheirConfigs) {
  for (const std::string name : {"paper-sampled", "robust"}) {
    const Result r = Run("check " + Quote(TSTUNE_SOURCE_DIR "/configs/" + name + ".json") + " --gains " +
                         Quote(TSTUNE_SOURCE_DIR "/configs/tuned/" + name + ".json") + " --max-spread 0.02 --junit " +
                         name + ".xml");
    EXPECT_EQ(r.exit_code, 0) << name << "\n" << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr(" 0 failed")) << name;
    EXPECT_TRUE(WellFormedXml(Path(name + ".xml"))) << name;
  }
  // The same gate fails the paper's own gains on the robust set (a joint never settles).
  EXPECT_EQ(Run("check " + Quote(TSTUNE_SOURCE_DIR "/configs/robust.json") + " --max-spread 0.02").exit_code, 1);
}

TEST_F(GateTest, CheckThresholdFromConfigFailsAndFlagOverridesIt) {
  WriteFile(dir_ / "strict.json", R"({"check": {"max_iae": 0.1}})");
  EXPECT_EQ(Run("check strict.json").exit_code, 1);
  EXPECT_EQ(Run("check strict.json --max-iae 1").exit_code, 0);
}

TEST_F(GateTest, CheckBadInputIsExitCodeTwo) {
  Result r = Run("check " + Quote(kPaper));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("no thresholds"));
  r = Run("check " + Quote(kPaper) + " --max-spread -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--max-spread"));
  WriteFile(dir_ / "bad.json", R"({"check": {"max_sprad": 0.1}})");
  r = Run("check bad.json --max-iae 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("check.max_sprad: unknown key"));
  EXPECT_EQ(r.ErrLines(), 1);
  r = Run("check " + Quote(kPaper) + " --max-iae 1 --gains missing.json --junit j.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "j.xml"));
  r = Run("check " + Quote(kPaper) + " --max-iae 1 --threads -2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--threads"));
  EXPECT_EQ(r.ErrLines(), 1);
}

TEST_F(GateTest, CompareShowsRelativeDifferencesAgainstTheFirst) {
  WriteFile(dir_ / "slow.json", R"({"controller": "time_synchronized", "gains": {"zeta1": 0.5}})");
  const Result r =
      Run("compare " + Quote(kPaper) + " " + Quote(kPaperGains) + " slow.json --markdown table.md --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Halving zeta1 slows convergence: IAE goes up, shown as a positive relative change.
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(IAE total \[rad s\]\s+0\.464\d*\s+\S+ \(\+\d+%\))"))) << r.out;
  const std::string md = ReadFile(dir_ / "table.md");
  EXPECT_EQ(Count(md, "\n"), 2 + 6);  // header, rule, six metrics
  EXPECT_THAT(md, HasSubstr("| post-fault max \\|e\\| [rad] |"));
  EXPECT_THAT(md, HasSubstr("slow.json |"));
}

TEST_F(GateTest, ReportRendersPlotsAndTables) {
  const Result tune = Run("tune " + Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json") +
                          " --budget 6 --set scenario.duration=3 --set tuning.local.enabled=false"
                          " --threads 2 --out run --no-report");
  ASSERT_EQ(tune.exit_code, 0) << tune.err;
  EXPECT_FALSE(fs::exists(dir_ / "run" / "report.md"));
  const Result r = Run("report run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = ReadFile(dir_ / "run" / "report.md");
  for (const char* png :
       {"errors_log.png", "errors_normalised.png", "torques.png", "iae_bars.png", "convergence.png"}) {
    EXPECT_THAT(md, HasSubstr(std::string("](report/") + png + ")")) << png;
    EXPECT_TRUE(fs::exists(dir_ / "run" / "report" / png)) << png;
    // A PNG file starts with its 8-byte signature.
    EXPECT_EQ(ReadFile(dir_ / "run" / "report" / png).substr(1, 3), "PNG") << png;
    const std::string script = std::string(png).substr(0, std::string(png).size() - 4) + ".gp";
    EXPECT_TRUE(fs::exists(dir_ / "run" / "report" / script)) << script;
  }
  // The budget is the total: 1 for the start point, 4 for the screening stage (15 of the
  // stand-in at a fifth each and 1 of its run's best on the config's cost), 1 global.
  EXPECT_THAT(md, HasSubstr("| screen | 15 |"));
  EXPECT_THAT(md, HasSubstr("| screen_full | 1 |"));
  EXPECT_THAT(md, HasSubstr("| global | 1 |"));
  EXPECT_THAT(md, HasSubstr("| zeta1 | 1 |"));
  // No temporary left behind.
  for (const auto& entry : fs::directory_iterator(dir_ / "run" / "report")) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

TEST_F(GateTest, TuneByDefaultLeavesAnotherConfigsRunAlone) {
  fs::create_directories(dir_ / "tuning_runs" / "paper-sampled");
  WriteFile(dir_ / "tuning_runs" / "paper-sampled" / "config.json", "{\"name\": \"other\"}\n");
  WriteFile(dir_ / "tuning_runs" / "paper-sampled" / "history.jsonl", "");
  const Result r =
      Run("tune " + Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json") +
          " --budget 4 --set scenario.duration=1 --set tuning.local.enabled=false --threads 2 --no-report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("this one goes to tuning_runs/paper-sampled-2"));
  EXPECT_TRUE(fs::exists(dir_ / "tuning_runs" / "paper-sampled-2" / "gains.json"));
  EXPECT_EQ(ReadFile(dir_ / "tuning_runs" / "paper-sampled" / "config.json"), "{\"name\": \"other\"}\n");
  EXPECT_FALSE(fs::exists(dir_ / "tuning_runs" / "paper-sampled" / "gains.json"));
}

TEST_F(GateTest, ReportWithoutGnuplotSaysHowToRender) {
  ASSERT_EQ(Run("tune " + Quote(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json") +
                " --budget 4 --set scenario.duration=2 --set tuning.local.enabled=false --threads 2"
                " --out run --no-report")
                .exit_code,
            0);
  // An empty PATH: gnuplot cannot be found.
  const Result r = Run("report run", "PATH=/nonexistent ");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = ReadFile(dir_ / "run" / "report.md");
  EXPECT_THAT(md, HasSubstr("gnuplot not found"));
  EXPECT_THAT(md, HasSubstr("gnuplot \"$f\""));
  EXPECT_TRUE(fs::exists(dir_ / "run" / "report" / "errors_log.gp"));
  EXPECT_TRUE(fs::exists(dir_ / "run" / "report" / "error_tuned.dat"));
  EXPECT_FALSE(fs::exists(dir_ / "run" / "report" / "errors_log.png"));
}

TEST_F(GateTest, ReportOfADirectoryThatIsNoRunIsBadInput) {
  const Result r = Run("report nowhere");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("nowhere/config.json: cannot read file"));
}

}  // namespace
}  // namespace tstune
