// A seeded, structure-aware mutation fuzzer for URDF files (beside the config fuzzer,
// tests/io/config_fuzz_test.cc). Each input is a mutation of a bundled URDF: bytes
// flipped, XML markup and extreme numbers spliced in, whole elements duplicated or
// removed, attribute values replaced, nesting and comments wrapped around elements.
// Whatever it is, reading the chain must end in a chain or a ConfigError naming the file:
// no crash, no other exception, no hang. TSTUNE_URDF_FUZZ_ITERATIONS sets the count (CI
// runs more under the sanitizers).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tstune/errors.h"
#include "tstune/model/urdf_chain.h"

namespace tstune {
namespace {

struct Entry {
  std::string text, root, tip;
};

std::vector<Entry> Corpus() {
  std::vector<Entry> corpus;
  for (const auto& [file, tip] :
       {std::pair{"two_link.urdf", "tip"}, std::pair{"planar3.urdf", "tip"}, std::pair{"ur5.urdf", "tool0"}}) {
    std::ifstream in(std::string(TSTUNE_SOURCE_DIR "/configs/urdf/") + file);
    std::stringstream text;
    text << in.rdbuf();
    corpus.push_back({text.str(), "base_link", tip});
  }
  return corpus;
}

// [begin, end) of a whole element <tag ...>...</tag> or <tag .../> starting at a '<' near
// `at`, or {npos, npos}.
std::pair<size_t, size_t> ElementNear(const std::string& text, size_t at) {
  const size_t open = text.find('<', at);
  if (open == std::string::npos || open + 1 >= text.size() ||
      !std::isalpha(static_cast<unsigned char>(text[open + 1]))) {
    return {std::string::npos, std::string::npos};
  }
  size_t name_end = open + 1;
  while (name_end < text.size() &&
         (std::isalnum(static_cast<unsigned char>(text[name_end])) || text[name_end] == '_')) {
    ++name_end;
  }
  const std::string name = text.substr(open + 1, name_end - open - 1);
  const size_t tag_end = text.find('>', open);
  if (tag_end == std::string::npos) return {std::string::npos, std::string::npos};
  if (text[tag_end - 1] == '/') return {open, tag_end + 1};
  const size_t close = text.find("</" + name + ">", tag_end);
  if (close == std::string::npos) return {std::string::npos, std::string::npos};
  return {open, close + name.size() + 3};
}

std::string Mutate(std::string text, std::mt19937_64* rng) {
  static const std::vector<std::string> tokens = {
      "<",
      ">",
      "/>",
      "</link>",
      "</joint>",
      "<!--",
      "-->",
      "<![CDATA[",
      "]]>",
      "<?x ?>",
      "\"",
      "'",
      "&amp;",
      "&#0;",
      "&#10;",
      "&bogus;",
      "\xff",
      "\xc3",
      "nan",
      "inf",
      "1e999",
      "-1e308",
      "1e-320",
      "-1",
      "0",
      "",
      " xyz=\"1 2\"",
      " rpy=\"1e400 0 0\"",
      "<inertia ixx=\"-1\"/>",
      "<mass value=\"0\"/>",
      "<joint name=\"f\" type=\"floating\"><parent link=\"base_link\"/><child link=\"x\"/></joint>",
      "<link name=\"base_link\"/>",
      "<mimic joint=\"j\" multiplier=\"nan\"/>",
      "<axis xyz=\"0 0 0\"/>",
      "<a>",
      "</a>",
      "<a x=\"/>\">",
      "<!-- </a></a></a> -->"};
  static const std::vector<std::string> values = {"",        "nan",       "-0",    "1e-320", "1e308", "-1",       "0 0",
                                                  "1 2 3 4", "base_link", "tool0", "\xff",   "a,b",   "1e999 0 0"};
  const int rounds = 1 + static_cast<int>((*rng)() % 4);
  for (int r = 0; r < rounds; ++r) {
    const size_t at = text.empty() ? 0 : (*rng)() % (text.size() + 1);
    switch ((*rng)() % 8) {
      case 0:
        if (at < text.size()) text[at] = static_cast<char>((*rng)() & 0xFF);
        break;
      case 1: text.insert(at, tokens[(*rng)() % tokens.size()]); break;
      case 2:
        if (at < text.size()) text.erase(at, 1 + (*rng)() % 32);
        break;
      case 3: {  // a whole element twice, or gone
        const auto [begin, end] = ElementNear(text, at);
        if (begin == std::string::npos) break;
        if ((*rng)() % 2) {
          text.insert(end, text.substr(begin, end - begin));
        } else {
          text.erase(begin, end - begin);
        }
        break;
      }
      case 4: {  // an attribute's value replaced
        const size_t quote = text.find("=\"", at);
        if (quote == std::string::npos) break;
        const size_t close = text.find('"', quote + 2);
        if (close == std::string::npos) break;
        text.replace(quote + 2, close - quote - 2, values[(*rng)() % values.size()]);
        break;
      }
      case 5: {  // an element wrapped in nesting, real or hidden in comments
        const auto [begin, end] = ElementNear(text, at);
        if (begin == std::string::npos) break;
        const int depth = 1 + static_cast<int>((*rng)() % 100);
        std::string open, close;
        for (int k = 0; k < depth; ++k) open += (*rng)() % 4 ? "<n>" : "<!-- </n> -->";
        for (int k = 0; k < depth; ++k) close += "</n>";
        text.insert(end, close);
        text.insert(begin, open);
        break;
      }
      case 6: text.resize(at); break;
      default: {  // a slice duplicated
        const size_t from = text.empty() ? 0 : (*rng)() % text.size();
        text.insert(at, text.substr(from, 1 + (*rng)() % 80));
      }
    }
  }
  return text;
}

TEST(UrdfFuzz, EveryMutatedFileIsAChainOrAConfigError) {
  const std::vector<Entry> corpus = Corpus();
  ASSERT_EQ(corpus.size(), 3u);
  for (const Entry& e : corpus) ASSERT_GT(e.text.size(), 100u);
  const char* env = std::getenv("TSTUNE_URDF_FUZZ_ITERATIONS");
  const long iterations = env ? std::atol(env) : 3000;
  std::mt19937_64 rng(20261221);
  long accepted = 0, refused = 0;
  for (long k = 0; k < iterations; ++k) {
    const Entry& e = corpus[static_cast<size_t>(k) % corpus.size()];
    const std::string text = Mutate(e.text, &rng);
    try {
      LoadUrdfChainFromText(text, "fuzz.urdf", e.root, e.tip);
      ++accepted;
    } catch (const ConfigError& error) {
      ++refused;
      const std::string message = error.what();
      ASSERT_EQ(message.rfind("fuzz.urdf", 0), 0u) << "the message names the file first: " << message;
      ASSERT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    } catch (const std::exception& other) {
      FAIL() << "iteration " << k << ": " << other.what() << "\n" << text.substr(0, 2000);
    }
  }
  std::printf("%ld accepted, %ld refused\n", accepted, refused);
  // Both outcomes happen: the mutations neither all break nor all spare the file.
  EXPECT_GT(accepted, iterations / 50);
  EXPECT_GT(refused, iterations / 50);
}

}  // namespace
}  // namespace tstune
