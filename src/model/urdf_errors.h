// The one-line ConfigError of a bad URDF: "PATH: <rule>", "PATH: link 'NAME': <rule>" or
// "PATH: joint 'NAME': <rule>".
#pragma once

#include <string>

#include "tstune/errors.h"
#include "tstune/utf8.h"

namespace tstune {

class UrdfErrors {
 public:
  explicit UrdfErrors(const std::string& path) : path_(path) {}
  // The message stays one line whatever the file holds: control characters in names or
  // values become '?', and a name or value longer than 80 characters is cut.
  [[noreturn]] void File(const std::string& rule) const { throw ConfigError(Printable(path_ + ": " + rule)); }
  [[noreturn]] void Link(const std::string& name, const std::string& rule) const {
    File("link '" + Short(name) + "': " + rule);
  }
  [[noreturn]] void Joint(const std::string& name, const std::string& rule) const {
    File("joint '" + Short(name) + "': " + rule);
  }
  // At most 80 bytes, and bytes that are not UTF-8 shown as '?': the message is one line
  // of text, whatever the file holds.
  static std::string Short(const std::string& text) {
    std::string shown = text.size() > 80 ? text.substr(0, 80) + "..." : text;
    if (!IsValidUtf8(shown)) {
      for (char& c : shown) c = static_cast<unsigned char>(c) >= 0x80 ? '?' : c;
    }
    return shown;
  }
  static std::string Printable(std::string text) {
    for (char& c : text) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    }
    return text;
  }

 private:
  std::string path_;
};

}  // namespace tstune
