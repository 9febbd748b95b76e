#include "io/json_text.h"

#include <set>
#include <vector>

#include "tstune/errors.h"

namespace tstune {
namespace {

// nlohmann's messages start "[json.exception.parse_error.101] parse error at line 3, ...".
std::string WithoutPrefix(const std::string& what) {
  const auto close = what.find("] ");
  return close == std::string::npos ? what : what.substr(close + 2);
}

}  // namespace

bool IsValidUtf8(const std::string& text) {
  size_t i = 0;
  const size_t n = text.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(text[i]);
    int follow = 0;
    unsigned min = 0;
    if (c < 0x80)
      follow = 0;
    else if ((c & 0xE0) == 0xC0)
      follow = 1, min = 0x80;
    else if ((c & 0xF0) == 0xE0)
      follow = 2, min = 0x800;
    else if ((c & 0xF8) == 0xF0)
      follow = 3, min = 0x10000;
    else
      return false;
    if (i + static_cast<size_t>(follow) >= n && follow > 0) return false;
    unsigned code = follow == 0 ? c : (c & (0x3F >> follow));
    for (int k = 1; k <= follow; ++k) {
      const auto d = static_cast<unsigned char>(text[i + static_cast<size_t>(k)]);
      if ((d & 0xC0) != 0x80) return false;
      code = (code << 6) | (d & 0x3F);
    }
    if (follow > 0 && (code < min || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF))) return false;
    i += static_cast<size_t>(follow) + 1;
  }
  return true;
}

nlohmann::json ParseJsonText(const std::string& text, const std::string& source) {
  if (text.size() > kMaxJsonBytes) {
    throw ConfigError(source + ": " + std::to_string(text.size()) + " bytes; a JSON input may have at most " +
                      std::to_string(kMaxJsonBytes) + " bytes");
  }
  // The parser reports its events in order: a stack of the keys seen in each open object
  // finds a repeated key (nlohmann would keep the last one silently).
  std::vector<std::set<std::string>> keys;
  const nlohmann::json::parser_callback_t check = [&](int depth, nlohmann::json::parse_event_t event,
                                                      nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (depth > kMaxJsonDepth) {
      throw ConfigError(source + ": nested deeper than " + std::to_string(kMaxJsonDepth) +
                        " levels; a config needs a few");
    }
    if (event == Event::object_start) keys.emplace_back();
    if (event == Event::object_end && !keys.empty()) keys.pop_back();
    if (event == Event::key && !keys.empty()) {
      const std::string key = parsed.get<std::string>();
      if (!keys.back().insert(key).second) {
        const std::string shown = key.size() > 40 ? key.substr(0, 37) + "..." : key;
        throw ConfigError(source + ": key \"" + shown + "\" appears twice in one object; give it once");
      }
    }
    return true;
  };
  try {
    // Comments (// and /* */) are allowed, so that a config can explain itself
    // (configs/template.json); they are not kept in the resolved config.
    return nlohmann::json::parse(text, check, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(source + ": invalid JSON, " + WithoutPrefix(e.what()));
  } catch (const nlohmann::json::out_of_range& e) {
    throw ConfigError(source + ": invalid JSON, " + WithoutPrefix(e.what()) +
                      " (a number must fit a double, at most about 1.8e308)");
  }
}

}  // namespace tstune
