// history.jsonl: records round-trip, a torn last line is cut and evaluated again, a
// resumed search answers from the file and ends where the uninterrupted one did, and a
// history of another search throws HistoryMismatch. The optim layer's searches on
// synthetic problems, kept by the io layer's history file.
#include "tstune/io/history_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optim/synthetic_problem.h"
#include "support/temp_dir.h"
#include "tstune/errors.h"
#include "tstune/optim/tuner.h"

namespace tstune {
namespace {

using test::FileText;
using test::QuadraticProblem;
using test::TempDir;
using test::TextLines;
using test::TwoBowlProblem;

const Eigen::Vector3d kTarget(2.5, 2.5, 0.8);

// Tune with options on `threads` threads, recording into the history at path (resume:
// replaying from it).
TunerSummary TuneLogged(TunerOptions options, const Problem& problem, const std::string& path, bool resume,
                        int threads) {
  HistoryFile log(path, resume);
  options.history = &log;
  options.threads = threads;
  TunerSummary summary;
  Tune(options, problem, &summary);
  return summary;
}

// Leaves the history at path as a kill mid-write would: the first `kept` of its lines,
// then a third of the next.
void TearHistoryAfter(const std::string& path, const std::vector<std::string>& lines, size_t kept) {
  std::ofstream out(path, std::ios::trunc);
  for (size_t k = 0; k < kept; ++k) out << lines[k] << "\n";
  out << lines[kept].substr(0, lines[kept].size() / 3);
}

TunerOptions SmallSearch(HistoryFile* log) {
  TunerOptions options = test::SyntheticOptions();
  options.evaluations = 60;
  options.local_iterations = 4;
  options.history = log;
  return options;
}

// A small search on the constrained quadratic, recorded into a fresh history at path.
void RecordSmallSearch(const std::string& path, const nlohmann::json& identity = nullptr) {
  const QuadraticProblem problem(kTarget, true);
  HistoryFile log(path, /*resume=*/false, identity);
  TunerSummary summary;
  Tune(SmallSearch(&log), problem, &summary);
}

TEST(EvaluationRecord, RoundTripsThroughJson) {
  EvaluationRecord r;
  r.key = {Stage::kGlobal, 1, 7};
  r.z = Eigen::Vector3d(0.1, -2.0, 1.0 / 3.0);
  r.fields.numbers["cost"] = 1.25;
  r.fields.integers["failures"] = 2;
  r.fields.lists["constraints"] = {-0.5};
  r.fields.tables["terms_by_case"] = {{1.0, 2.0}, {3.0, 4.0}};
  r.fields.groups["gains"] = {{"a", 0.5}, {"b", 1e-300}};
  r.elapsed = 0.75;
  const nlohmann::json line = RecordToJson(r);
  EXPECT_EQ(line.at("stage"), "global");
  EXPECT_EQ(line.at("island"), 1);
  EXPECT_EQ(line.at("index"), 7);
  EXPECT_EQ(line.at("cost"), 1.25);
  const EvaluationRecord back = RecordFromJson(nlohmann::json::parse(line.dump()));
  EXPECT_EQ(back.key.stage, r.key.stage);
  EXPECT_EQ(back.key.island, r.key.island);
  EXPECT_EQ(back.key.index, r.key.index);
  EXPECT_EQ(back.z, r.z);
  EXPECT_EQ(back.fields, r.fields);
  EXPECT_EQ(back.elapsed, r.elapsed);
  EXPECT_EQ(RecordToJson(back), line);
}

TEST(EvaluationRecord, WithoutElapsedIsNull) {
  EvaluationRecord r;
  r.z = Eigen::Vector2d(1.0, 2.0);
  EXPECT_TRUE(RecordToJson(r).at("elapsed").is_null());
  EXPECT_TRUE(std::isnan(RecordFromJson(RecordToJson(r)).elapsed));
}

// The record's accessors read what the problem wrote and name a field that is missing or
// of another kind; an empty list and an empty table are one JSON value, so each reads as
// the other.
TEST(RecordFields, AccessorsNameAMissingOrMistypedField) {
  RecordFields f;
  f.numbers["cost"] = 2.0;
  f.integers["failures"] = 3;
  f.lists["none"] = {};
  EXPECT_EQ(f.Number("failures"), 3.0);
  EXPECT_EQ(f.Integer("cost"), 2);
  EXPECT_TRUE(f.Table("none").empty());
  EXPECT_TRUE(f.Has("none"));
  EXPECT_FALSE(f.Has("absent"));
  f.numbers["fraction"] = 0.5;
  try {
    f.Integer("fraction");
    ADD_FAILURE() << "a fraction read as a whole number";
  } catch (const RecordError& e) {
    EXPECT_NE(std::string(e.what()).find("\"fraction\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(f.List("cost"), RecordError);
  EXPECT_THROW(f.GroupOf("gains"), RecordError);
  EXPECT_THROW(f.Number("absent"), RecordError);
}

// history.jsonl holds numbers only: a field of another kind, or a stage the tuner does not
// have, makes the line unreadable (a corrupt line, evaluated again), naming what is wrong.
TEST(HistoryRecord, AFieldOrStageOfAnotherKindIsRefusedNamingIt) {
  EvaluationRecord r;
  r.z = Eigen::Vector2d(1.0, 2.0);
  nlohmann::json line = RecordToJson(r);
  line["note"] = "text";
  try {
    RecordFromJson(line);
    ADD_FAILURE() << "a text field was read";
  } catch (const RecordError& e) {
    EXPECT_NE(std::string(e.what()).find("\"note\""), std::string::npos) << e.what();
  }
  line.erase("note");
  line["stage"] = "warmup";
  EXPECT_THROW(RecordFromJson(line), RecordError);
  for (Stage stage :
       {Stage::kInitial, Stage::kScreen, Stage::kScreenFull, Stage::kGlobal, Stage::kPolish, Stage::kLocal}) {
    r.key.stage = stage;
    EXPECT_EQ(RecordFromJson(RecordToJson(r)).key.stage, stage) << StageName(stage);
  }
}

// What a history line may hold that the fields cannot: a null (a value that was not
// finite) reads as NaN, a key field that is no whole number of its type is refused (a cast
// of 1e300 to int is undefined), and no field may take a name the history writes itself.
TEST(HistoryRecord, NullsReadAsNaNAndKeyFieldsMustBeWholeNumbers) {
  EvaluationRecord r;
  r.z = Eigen::Vector2d(1.0, 2.0);
  nlohmann::json line = RecordToJson(r);
  line["terms"] = nlohmann::json::parse(R"([1.0, null])");
  line["smooth"] = nullptr;
  const EvaluationRecord back = RecordFromJson(line);
  ASSERT_EQ(back.fields.List("terms").size(), 2u);
  EXPECT_TRUE(std::isnan(back.fields.List("terms")[1]));
  EXPECT_TRUE(std::isnan(back.fields.Number("smooth")));
  for (const nlohmann::json& bad : {nlohmann::json(1e300), nlohmann::json(0.5), nlohmann::json(4294967296LL)}) {
    nlohmann::json wrong = RecordToJson(r);
    wrong["island"] = bad;
    EXPECT_THROW(RecordFromJson(wrong), RecordError) << bad;
  }
  r.fields.numbers["index"] = 1.0;
  EXPECT_THROW(RecordToJson(r), std::logic_error);
}

// The generic problem's own record fields, and their restoration.
TEST(Problem, DefaultDescribeAndRestoreRoundTrip) {
  const QuadraticProblem problem(kTarget, /*constrained=*/true);
  const Evaluation e = problem.At(Eigen::Vector3d(1.0, 1.5, 0.6));
  const Evaluation back = problem.Restore(
      FieldsFromJson(nlohmann::json::parse(FieldsToJson(problem.Describe(Eigen::Vector3d::Zero(), e)).dump())));
  EXPECT_EQ(back.cost, e.cost);
  EXPECT_EQ(back.constraints, e.constraints);
  EXPECT_EQ(back.residuals, e.residuals);
}

// A run recorded to a file, and the same run resumed from it: every evaluation is
// answered from the file, nothing is evaluated, and the result is the same.
TEST(HistoryFile, ResumeAnswersFromTheFile) {
  TempDir dir;
  const std::string path = dir / "history.jsonl";
  TunerSummary first;
  const QuadraticProblem a(kTarget, true);
  {
    HistoryFile log(path, /*resume=*/false);
    Tune(SmallSearch(&log), a, &first);
  }
  const long recorded = static_cast<long>(TextLines(FileText(path)).size());
  EXPECT_EQ(recorded, static_cast<long>(a.evaluated().size()));
  EXPECT_EQ(recorded, 1 + first.global.evaluations + first.local.evaluations);

  const QuadraticProblem b(kTarget, true);
  TunerSummary second;
  {
    HistoryFile log(path, /*resume=*/true);
    EXPECT_EQ(static_cast<long>(log.recorded()), recorded);
    Tune(SmallSearch(&log), b, &second);
  }
  EXPECT_TRUE(b.evaluated().empty()) << b.evaluated().size() << " evaluated again";
  EXPECT_EQ(second.best_z, first.best_z);
  EXPECT_EQ(second.best.cost, first.best.cost);
  EXPECT_EQ(second.global.replayed + second.local.replayed + 1, recorded);
  EXPECT_EQ(static_cast<long>(TextLines(FileText(path)).size()), recorded) << "nothing appended";
}

TEST(HistoryFile, TornLastLineIsCutAndEvaluatedAgain) {
  TempDir dir;
  const std::string path = dir / "history.jsonl";
  const QuadraticProblem a(kTarget, true);
  TunerSummary first;
  {
    HistoryFile log(path, false);
    Tune(SmallSearch(&log), a, &first);
  }
  // Keep the first 10 lines, and half of the 11th without its newline.
  const std::vector<std::string> lines = TextLines(FileText(path));
  ASSERT_GT(lines.size(), 11u);
  {
    std::ofstream out(path, std::ios::trunc);
    for (int k = 0; k < 10; ++k) out << lines[k] << "\n";
    out << lines[10].substr(0, lines[10].size() / 2);
  }
  const QuadraticProblem b(kTarget, true);
  TunerSummary second;
  {
    HistoryFile log(path, true);
    EXPECT_EQ(log.recorded(), 10u);
    Tune(SmallSearch(&log), b, &second);
  }
  EXPECT_EQ(b.evaluated().size(), a.evaluated().size() - 10) << "the torn record is evaluated again";
  EXPECT_EQ(second.best_z, first.best_z);
  const std::string text = FileText(path);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  for (const std::string& line : TextLines(text)) {
    EXPECT_NO_THROW(RecordFromJson(nlohmann::json::parse(line))) << line;
  }
  EXPECT_EQ(TextLines(text).size(), lines.size());
}

// Killed in the middle of a generation (the history ends part-way through a batch, its
// last line torn), a resumed search with any algorithm, batch ones included, replays what
// is on record, evaluates the rest, and ends where the uninterrupted one did.
TEST(HistoryFile, KilledMidBatchEveryAlgorithmResumesToTheSameResult) {
  for (const char* algorithm :
       {"auto", "PAGMO_CMAES", "PAGMO_CMAES_IPOP", "PAGMO_CMAES_IPOP_AL", "PAGMO_SADE", "GN_CRS2_LM", "RBF_DYCORS"}) {
    TempDir dir;
    const std::string path = dir / "history.jsonl";
    TunerOptions options = test::SyntheticOptions();
    options.algorithm = algorithm;
    options.evaluations = 300;
    const QuadraticProblem a(kTarget, true);
    const TunerSummary first = TuneLogged(options, a, path, false, options.threads);
    const std::vector<std::string> lines = TextLines(FileText(path));
    // 1 start point + 8 (island 0's first population) + 5: five points into a generation
    // (RBF_DYCORS: into its initial design of 8).
    const size_t kept = 14;
    ASSERT_GT(lines.size(), kept + 1) << algorithm;
    TearHistoryAfter(path, lines, kept);
    const QuadraticProblem b(kTarget, true);
    const TunerSummary second = TuneLogged(options, b, path, true, 1);  // and on another thread count
    EXPECT_EQ(b.evaluated().size(), a.evaluated().size() - kept) << algorithm;
    EXPECT_EQ(second.best_z, first.best_z) << algorithm;
    EXPECT_EQ(second.best.cost, first.best.cost) << algorithm;
    EXPECT_EQ(TextLines(FileText(path)).size(), lines.size()) << algorithm;
  }
}

// The screening stage's records (stage "screen", the stand-in's evaluations, and
// "screen_full", its runs' bests on the problem) replay like the others: killed in the
// screening stage or in the global stage after it, a resumed search ends where the
// uninterrupted one did.
TEST(HistoryFile, KilledInTheScreeningOrTheGlobalStageResumesToTheSameResult) {
  TunerOptions options = test::SyntheticOptions();
  options.evaluations = 200;
  options.local = false;
  for (const bool in_screening : {true, false}) {
    TempDir dir;
    const std::string path = dir / "history.jsonl";
    const TwoBowlProblem a(0.45);
    const TunerSummary first = TuneLogged(options, a, path, false, 2);
    ASSERT_TRUE(first.screen.ran());
    ASSERT_GE(first.screen_full.evaluations, 2);
    const std::vector<std::string> lines = TextLines(FileText(path));
    // Cut after the second run's best on the problem, or 12 records into the global stage.
    size_t kept = 0;
    for (int full = 0, global = 0; kept < lines.size(); ++kept) {
      const std::string stage = nlohmann::json::parse(lines[kept]).at("stage");
      full += stage == "screen_full";
      global += stage == "global";
      if ((in_screening && full == 2) || (!in_screening && global == 12)) break;
    }
    ++kept;
    ASSERT_GT(lines.size(), kept + 1);
    TearHistoryAfter(path, lines, kept);
    const TwoBowlProblem b(0.45);
    const TunerSummary second = TuneLogged(options, b, path, true, 1);
    EXPECT_EQ(b.evaluated().size() + b.stand_in_evaluated().size(),
              a.evaluated().size() + a.stand_in_evaluated().size() - kept)
        << in_screening;
    EXPECT_EQ(second.screen_full.replayed, in_screening ? 2 : first.screen_full.evaluations) << in_screening;
    EXPECT_EQ(second.best_z, first.best_z) << in_screening;
    EXPECT_EQ(second.best.cost, first.best.cost) << in_screening;
    EXPECT_EQ(TextLines(FileText(path)).size(), lines.size()) << in_screening;
  }
}

// A history written without a screening stage (as by a build before it) is refused by a
// search with one before anything is appended to it, and replays with the share 0.
TEST(HistoryFile, AHistoryWithoutTheScreeningStageIsRefusedUntouched) {
  TempDir dir;
  const std::string path = dir / "history.jsonl";
  TunerOptions options = test::SyntheticOptions();
  options.evaluations = 100;
  options.local = false;
  options.screening_share = 0.0;
  const TwoBowlProblem a(0.45);
  const TunerSummary first = TuneLogged(options, a, path, false, options.threads);
  const std::string text = FileText(path);
  {
    const TwoBowlProblem b(0.45);
    TunerOptions screened = options;
    screened.screening_share = 0.8;
    EXPECT_THROW(TuneLogged(screened, b, path, true, options.threads), HistoryMismatch);
    EXPECT_TRUE(b.stand_in_evaluated().empty());
  }
  EXPECT_EQ(FileText(path), text);
  const TwoBowlProblem c(0.45);
  const TunerSummary replayed = TuneLogged(options, c, path, true, options.threads);
  EXPECT_EQ(replayed.best_z, first.best_z);
  EXPECT_TRUE(c.evaluated().empty());  // every evaluation answered from the file
}

TEST(HistoryFile, AnotherSearchThrowsHistoryMismatch) {
  TempDir dir;
  const std::string path = dir / "history.jsonl";
  RecordSmallSearch(path);
  // Another seed: island 1 starts elsewhere.
  {
    const QuadraticProblem b(kTarget, true);
    HistoryFile log(path, true);
    TunerOptions options = SmallSearch(&log);
    options.seed = 4;
    TunerSummary summary;
    EXPECT_THROW(Tune(options, b, &summary), HistoryMismatch);
  }
  // The same points without the constraint: the records have one constraint value too many.
  {
    const QuadraticProblem c(kTarget, false);
    HistoryFile log(path, true);
    TunerSummary summary;
    EXPECT_THROW(Tune(SmallSearch(&log), c, &summary), HistoryMismatch);
  }
}

TEST(HistoryFile, ARecordTheProblemCannotReadThrowsHistoryMismatch) {
  TempDir dir;
  const std::string path = dir / "history.jsonl";
  const QuadraticProblem problem(kTarget, true);
  {
    EvaluationRecord r;
    r.key = {Stage::kInitial, 0, 0};
    r.z = problem.StartPoint();
    r.fields.numbers["cost"] = 1.0;  // no constraints, no residuals
    std::ofstream(path) << RecordToJson(r).dump() << "\n";
  }
  HistoryFile log(path, true);
  TunerSummary summary;
  EXPECT_THROW(Tune(SmallSearch(&log), problem, &summary), HistoryMismatch);
}

TEST(HistoryFile, AHistoryOfAnotherIdentityIsRefusedNamingTheDifference) {
  TempDir dir;
  const std::string path = dir / "history.jsonl";
  const nlohmann::json identity = {{"tuning", {{"weights", {{"iae", 1.0}, {"torque_tv", 0.1}}}}}};
  RecordSmallSearch(path, identity);
  EXPECT_NO_THROW(HistoryFile(path, true, identity));
  nlohmann::json other = identity;
  other["tuning"]["weights"]["iae"] = 2.0;
  try {
    HistoryFile log(path, true, other);
    FAIL() << "replayed a history written for another config";
  } catch (const HistoryMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("tuning.weights.iae: 2.0 here, 1.0 in the history"), std::string::npos)
        << e.what();
  }
  // A history without a header cannot say what it was written for.
  const std::string bare = dir / "bare.jsonl";
  RecordSmallSearch(bare);
  EXPECT_THROW(HistoryFile(bare, true, identity), HistoryMismatch);
}

TEST(HistoryFile, ACorruptMiddleLineIsReportedWithItsNumber) {
  TempDir dir;
  const std::string path = dir / "history.jsonl";
  RecordSmallSearch(path);
  std::vector<std::string> lines = TextLines(FileText(path));
  ASSERT_GT(lines.size(), 20u);
  lines[9] = "{\"stage\": garbage";
  {
    std::ofstream out(path, std::ios::trunc);
    for (const std::string& line : lines) out << line << "\n";
  }
  HistoryFile log(path, true);
  EXPECT_EQ(log.recorded(), 9u);
  ASSERT_EQ(log.warnings().size(), 1u);
  EXPECT_NE(log.warnings()[0].find("line 10 is corrupt; it and the " + std::to_string(lines.size() - 10) +
                                   " line(s) after it are evaluated again"),
            std::string::npos)
      << log.warnings()[0];
}

TEST(HistoryFile, MissingFileToResumeFromThrows) {
  TempDir dir;
  EXPECT_THROW(HistoryFile(dir / "none.jsonl", true), std::runtime_error);
}

}  // namespace
}  // namespace tstune
