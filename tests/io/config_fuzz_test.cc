// A seeded mutation fuzzer for what a user hands tstune: config files, gains files and
// --set values. Each input is a mutation of a corpus entry (the bundled configs and
// tests/io/fuzz_corpus/, which holds the hostile cases of the hardening issue): bytes
// flipped, inserted, deleted or duplicated, structure tokens and extreme numbers spliced
// in, nesting wrapped around. Whatever it is, loading must end in a value or a ConfigError:
// no crash, no other exception, no hang (each input is parsed and validated, never
// simulated). TSTUNE_FUZZ_ITERATIONS sets the count (CI runs more under the sanitizers).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/json_reader.h"
#include "io/json_text.h"
#include "tstune/errors.h"
#include "tstune/io/config.h"
#include "tstune/io/tuning_config.h"

namespace tstune {
namespace {

std::vector<std::string> Corpus() {
  std::vector<std::string> corpus;
  for (const char* folder : {TSTUNE_SOURCE_DIR "/configs", TSTUNE_SOURCE_DIR "/tests/io/fuzz_corpus"}) {
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (entry.path().extension() != ".json") continue;
      std::ifstream in(entry.path());
      std::stringstream text;
      text << in.rdbuf();
      corpus.push_back(text.str());
    }
  }
  return corpus;
}

std::string Mutate(std::string text, std::mt19937_64* rng) {
  static const std::vector<std::string> tokens = {"{",
                                                  "}",
                                                  "[",
                                                  "]",
                                                  ",",
                                                  ":",
                                                  "\"",
                                                  "null",
                                                  "true",
                                                  "-",
                                                  "1e999",
                                                  "-1e308",
                                                  "1e-320",
                                                  "0",
                                                  "-1",
                                                  "nan",
                                                  "\"dt\": 0,",
                                                  "\"name\": \"a/b\"",
                                                  "\\u0000",
                                                  "\xff",
                                                  "\xc3",
                                                  "99999999999999999999",
                                                  "18446744073709551615",
                                                  "\"\"",
                                                  "1.5",
                                                  "{\"scenario\": {}}",
                                                  "\"faults\": [{}]",
                                                  "\"joint\": 7",
                                                  "\"count\": 100000",
                                                  "\"list\": []"};
  std::uniform_int_distribution<int> kind(0, 6);
  const int rounds = 1 + static_cast<int>((*rng)() % 4);
  for (int r = 0; r < rounds; ++r) {
    const size_t at = text.empty() ? 0 : (*rng)() % (text.size() + 1);
    switch (kind(*rng)) {
      case 0:
        if (at < text.size()) text[at] = static_cast<char>((*rng)() & 0xFF);
        break;
      case 1: text.insert(at, tokens[(*rng)() % tokens.size()]); break;
      case 2:
        if (at < text.size()) text.erase(at, 1 + (*rng)() % 16);
        break;
      case 3: text.resize(at); break;
      case 4: {  // duplicate a slice: repeated keys, repeated objects
        const size_t from = text.empty() ? 0 : (*rng)() % text.size();
        text.insert(at, text.substr(from, 1 + (*rng)() % 40));
        break;
      }
      case 5: {  // nest the whole value
        const int depth = 1 + static_cast<int>((*rng)() % 100);
        text = std::string(static_cast<size_t>(depth), '[') + text + std::string(static_cast<size_t>(depth), ']');
        break;
      }
      default: text.insert(at, std::to_string(static_cast<long>((*rng)() >> 1)));
    }
  }
  return text;
}

// A structure-aware mutation: one node of the parsed value replaced by an extreme or
// ill-typed value, or a key removed; the text stays valid JSON, so the validators of
// every field get exercised, not only the parser.
std::string MutateValue(const std::string& text, std::mt19937_64* rng) {
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text);
  } catch (const std::exception&) {
    return text;
  }
  nlohmann::json* node = &value;
  nlohmann::json* parent = nullptr;
  std::string key;
  for (int depth = 0; depth < 8 && (node->is_object() || node->is_array()) && !node->empty(); ++depth) {
    if ((*rng)() % 4 == 0) break;
    parent = node;
    if (node->is_object()) {
      auto it = node->begin();
      std::advance(it, static_cast<long>((*rng)() % node->size()));
      key = it.key();
      node = &it.value();
    } else {
      key.clear();
      node = &(*node)[(*rng)() % node->size()];
    }
  }
  static const std::vector<nlohmann::json> replacements = {
      nullptr,
      true,
      0,
      -1,
      1e308,
      -1e308,
      1e-320,
      0.5,
      2,
      7,
      100000,
      18446744073709551615ULL,
      "",
      "x",
      "abrupt",
      "sampled",
      nlohmann::json::array(),
      nlohmann::json::array({1.0}),
      nlohmann::json::array({0.0, 0.0, 0.0}),
      nlohmann::json::object(),
      nlohmann::json::parse(R"({"joint": 2, "onset": 1, "effectiveness": 0})")};
  if (parent && parent->is_object() && !key.empty() && (*rng)() % 5 == 0) {
    parent->erase(key);
  } else {
    *node = replacements[(*rng)() % replacements.size()];
  }
  return value.dump();
}

// Loads text as each kind of input; returns false when something other than a
// ConfigError came out.
bool LoadsCleanly(const std::string& text, std::string* what) {
  try {
    const nlohmann::json value = ParseJsonText(text, "fuzz.json");
    try {
      ParseConfig(value);  // as a config
    } catch (const ConfigError&) {
    }
    try {
      nlohmann::json document = nlohmann::json::object();
      ApplyGainsFile(&document, value, "gains.json");  // as a gains file
      ParseConfig(document);
    } catch (const ConfigError&) {
    }
    try {
      ParseTuningSettings(value);  // as a tuning section
    } catch (const ConfigError&) {
    }
  } catch (const ConfigError&) {
  } catch (const std::exception& e) {
    *what = e.what();
    return false;
  }
  try {  // as a --set value, onto the paper's config
    nlohmann::json document = nlohmann::json::object();
    ApplyOverride(&document, "scenario=" + text);
    ParseConfig(document);
  } catch (const ConfigError&) {
  } catch (const std::exception& e) {
    *what = std::string("--set: ") + e.what();
    return false;
  }
  return true;
}

TEST(ConfigFuzz, EveryMutatedInputLoadsOrIsAConfigError) {
  const std::vector<std::string> corpus = Corpus();
  ASSERT_GE(corpus.size(), 10u);
  const char* env = std::getenv("TSTUNE_FUZZ_ITERATIONS");
  const long iterations = env ? std::atol(env) : 20000;
  std::mt19937_64 rng(20261216);
  long accepted = 0;
  for (long i = 0; i < iterations; ++i) {
    const std::string& seed = corpus[rng() % corpus.size()];
    const std::string input = rng() % 2 ? MutateValue(seed, &rng) : Mutate(seed, &rng);
    std::string what;
    ASSERT_TRUE(LoadsCleanly(input, &what)) << "iteration " << i << ": " << what << "\ninput: " << input.substr(0, 400);
    try {
      ParseConfig(ParseJsonText(input, "fuzz.json"));
      ++accepted;
    } catch (const ConfigError&) {
    }
  }
  // Some mutations must stay valid configs, or the fuzzer only tests the JSON parser.
  EXPECT_GT(accepted, iterations / 100) << accepted << " of " << iterations << " mutated inputs were valid configs";
}

TEST(ConfigFuzz, TheHostileCorpusIsRefusedOrLoaded) {
  for (const std::string& text : Corpus()) {
    std::string what;
    EXPECT_TRUE(LoadsCleanly(text, &what)) << what << "\ninput: " << text.substr(0, 200);
  }
}

}  // namespace
}  // namespace tstune
