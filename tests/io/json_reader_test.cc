// Strict JSON reading (src/io/json_reader.h): Require's message, typed getters, Finish
// rejecting keys nothing read, vector sizes, and file errors that name the file.
#include "io/json_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/config_error.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace tstune {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using test::ErrorOf;

TEST(Require, PassesOrNamesFieldValueAndRule) {
  EXPECT_NO_THROW(Require(true, "scenario.dt", 0.0, "be > 0"));
  EXPECT_EQ(ErrorOf([] { Require(false, "scenario.dt", 0.0003, "divide the sample period 0.001"); }),
            "scenario.dt = 0.0003: must divide the sample period 0.001");
  EXPECT_EQ(ErrorOf([] { Require(false, "name", "a b", "be a plain name"); }), "name = \"a b\": must be a plain name");
}

TEST(Brief, ShortensLongValues) {
  EXPECT_EQ(Brief(1.5), "1.5");
  const std::string long_text = Brief(std::string(100, 'x'));
  EXPECT_EQ(long_text.size(), 60u);
  EXPECT_THAT(long_text, testing::EndsWith("..."));
}

TEST(JsonReader, ReadsTypedValuesWithFallbacks) {
  JsonReader r({{"a", 2.5}, {"n", 3}, {"b", true}, {"s", "x"}, {"child", {{"c", 1.0}}}}, "top");
  EXPECT_EQ(r.Number("a", 0.0), 2.5);
  EXPECT_EQ(r.Number("missing", 7.0), 7.0);
  EXPECT_EQ(r.Integer("n", 0), 3);
  EXPECT_EQ(r.Number("n", 0.0), 3.0) << "an integer is a number";
  EXPECT_TRUE(r.Boolean("b", false));
  EXPECT_EQ(r.String("s", ""), "x");
  JsonReader child = r.Object("child");
  EXPECT_EQ(child.path(), "top.child");
  EXPECT_EQ(child.Field("c"), "top.child.c");
  EXPECT_EQ(child.RequiredNumber("c"), 1.0);
  EXPECT_NO_THROW(child.Finish());
  EXPECT_NO_THROW(r.Finish());
  EXPECT_EQ(JsonReader(nlohmann::json(), "").Field("k"), "k")
      << "null reads as an empty object; top level has no prefix";
}

TEST(JsonReader, WrongTypesNameTheField) {
  JsonReader r({{"a", "text"}, {"n", 1.5}, {"b", 1}, {"s", 2}, {"o", 3}}, "top");
  EXPECT_THAT(ErrorOf([&] { r.Number("a", 0.0); }), HasSubstr("top.a: must be a number, got string"));
  EXPECT_THAT(ErrorOf([&] { r.Integer("n", 0); }), HasSubstr("top.n: must be an integer"));
  EXPECT_THAT(ErrorOf([&] { r.Boolean("b", false); }), HasSubstr("top.b: must be true or false"));
  EXPECT_THAT(ErrorOf([&] { r.String("s", ""); }), HasSubstr("top.s: must be a string"));
  EXPECT_THAT(ErrorOf([&] { r.Object("o"); }), HasSubstr("top.o: must be an object, got number"));
  EXPECT_THAT(ErrorOf([&] { r.RequiredNumber("absent"); }), HasSubstr("top.absent: is required"));
  EXPECT_THAT(ErrorOf([] { JsonReader(nlohmann::json::array(), ""); }), HasSubstr("config: must be an object"));
}

// An integer beyond the field's type is an error naming the value as written, never a
// wrapped one (the parser keeps 18446744073709551615 unsigned; read as a long it is -1).
TEST(JsonReader, IntegersBeyondTheirTypeAreRejectedNotWrapped) {
  const nlohmann::json doc = nlohmann::json::parse(
      R"({"max": 18446744073709551615, "big": 9223372036854775808, "long": 9223372036854775807,
          "low": -9223372036854775808, "int": 2147483648, "neg": -2147483649, "edge": -2147483648})");
  JsonReader r(doc, "top");
  EXPECT_EQ(ErrorOf([&] { r.Integer("max", 0); }),
            "top.max = 18446744073709551615: must be an integer from -9223372036854775808 to 9223372036854775807");
  EXPECT_THAT(ErrorOf([&] { r.Integer("big", 0); }), HasSubstr("top.big = 9223372036854775808: must be an integer"));
  EXPECT_EQ(r.Integer("long", 0), std::numeric_limits<long>::max());
  EXPECT_EQ(r.Integer("low", 0), std::numeric_limits<long>::min());
  EXPECT_THAT(ErrorOf([&] { r.Int("max", 0); }), HasSubstr("top.max = 18446744073709551615: must be an integer"));
  EXPECT_EQ(ErrorOf([&] { r.Int("int", 0); }),
            "top.int = 2147483648: must be an integer from -2147483648 to 2147483647");
  EXPECT_THAT(ErrorOf([&] { r.Int("neg", 0); }), HasSubstr("top.neg = -2147483649: must be an integer from"));
  EXPECT_EQ(r.Int("edge", 0), std::numeric_limits<int>::min());
  EXPECT_EQ(r.Int("absent", 7), 7);
}

TEST(JsonReader, FinishRejectsKeysNothingRead) {
  JsonReader r({{"dt", 1e-4}, {"dtt", 1e-4}}, "scenario");
  r.Number("dt", 0.0);
  r.Get("duration");  // asked for: a known key even when absent
  const std::string error = ErrorOf([&] { r.Finish(); });
  EXPECT_THAT(error, StartsWith("scenario.dtt: unknown key"));
  EXPECT_THAT(error, HasSubstr("known here: dt, duration"));
  r.Get("dtt");
  EXPECT_NO_THROW(r.Finish());
}

TEST(JsonReader, VectorChecksSizeAndEntries) {
  JsonReader r({{"q", {1.0, 2.0}}, {"three", {1, 2, 3}}, {"bad", {1.0, "x"}}, {"scalar", 1.0}}, "s");
  EXPECT_EQ(r.Vector("q", Eigen::VectorXd(), 2), Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(r.Vector("three", Eigen::VectorXd(), -1).size(), 3) << "size < 0: any length";
  EXPECT_THAT(ErrorOf([&] { r.Vector("three", Eigen::VectorXd(), 2); }),
              HasSubstr("s.three: must have 2 entries (one per joint), got 3"));
  EXPECT_THAT(ErrorOf([&] { r.Vector("bad", Eigen::VectorXd(), 2); }), HasSubstr("s.bad.1: must be a number"));
  EXPECT_THAT(ErrorOf([&] { r.Vector("scalar", Eigen::VectorXd(), 1); }),
              HasSubstr("s.scalar: must be an array of numbers"));
  EXPECT_EQ(r.Vector("absent", Eigen::Vector2d(5.0, 6.0), 2), Eigen::Vector2d(5.0, 6.0));
}

TEST(JsonReader, ObjectArrayNamesEachElement) {
  JsonReader r({{"faults", {{{"joint", 1}}, {{"joint", 2}}}}, {"none", nullptr}, {"bad", 1}}, "scenario");
  std::vector<JsonReader> faults = r.ObjectArray("faults");
  ASSERT_EQ(faults.size(), 2u);
  EXPECT_EQ(faults[1].path(), "scenario.faults.1");
  EXPECT_TRUE(r.ObjectArray("none").empty());
  EXPECT_THAT(ErrorOf([&] { r.ObjectArray("bad"); }), HasSubstr("scenario.bad: must be an array of objects"));
}

TEST(AsNumber, RejectsNonFinite) {
  EXPECT_EQ(AsNumber(2.0, "x"), 2.0);
  EXPECT_THAT(ErrorOf([] { AsNumber(std::numeric_limits<double>::infinity(), "x"); }),
              HasSubstr("x = null: must be finite"));
  EXPECT_THAT(ErrorOf([] { AsNumber(true, "flag"); }), HasSubstr("flag: must be a number, got boolean"));
}

class LoadJsonFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (std::filesystem::temp_directory_path() / "tstune_json_XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(LoadJsonFileTest, ParsesAFile) {
  EXPECT_EQ(LoadJsonFile(Write("ok.json", R"({"a": [1, 2]})")), nlohmann::json({{"a", {1, 2}}}));
}

TEST_F(LoadJsonFileTest, ErrorsNameTheFile) {
  const std::string missing = (dir_ / "missing.json").string();
  EXPECT_EQ(ErrorOf([&] { LoadJsonFile(missing); }), missing + ": cannot read file");
  const std::string bad = Write("bad.json", "{\"a\": 1,\n \"b\": }");
  const std::string error = ErrorOf([&] { LoadJsonFile(bad); });
  EXPECT_THAT(error, StartsWith(bad + ": invalid JSON, parse error at line 2"));
  EXPECT_EQ(error.find("[json.exception"), std::string::npos) << "nlohmann's prefix is dropped: " << error;
  EXPECT_THAT(ErrorOf([&] { LoadJsonFile(Write("empty.json", "")); }),
              StartsWith((dir_ / "empty.json").string() + ": invalid JSON"));
}

}  // namespace
}  // namespace tstune
