// The one-line ConfigError of a bad URDF: "PATH: <rule>", "PATH: link 'NAME': <rule>" or
// "PATH: joint 'NAME': <rule>".
#pragma once

#include <string>

#include "tstune/errors.h"

namespace tstune {

class UrdfErrors {
 public:
  explicit UrdfErrors(const std::string& path) : path_(path) {}
  [[noreturn]] void File(const std::string& rule) const { throw ConfigError(path_ + ": " + rule); }
  [[noreturn]] void Link(const std::string& name, const std::string& rule) const {
    File("link '" + name + "': " + rule);
  }
  [[noreturn]] void Joint(const std::string& name, const std::string& rule) const {
    File("joint '" + name + "': " + rule);
  }

 private:
  std::string path_;
};

}  // namespace tstune
