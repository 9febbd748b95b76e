#include "model/urdf_precheck.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <vector>

#include <tinyxml.h>

namespace tstune {
namespace {

// Whether text is whitespace-separated finite numbers (no overflow, no trailing junk).
bool FiniteNumbers(const char* text) {
  std::istringstream tokens(text);
  std::string token;
  while (tokens >> token) {
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || errno == ERANGE || !std::isfinite(x)) return false;
  }
  return true;
}

// The attributes of `element` are numbers, but for <mimic joint="...">: the elements
// below are those urdfdom reads numbers from.
void CheckAttributes(const TiXmlElement& element, const std::string& where, const std::string& owner, bool joint,
                     const UrdfErrors& errors) {
  for (const TiXmlAttribute* a = element.FirstAttribute(); a != nullptr; a = a->Next()) {
    if (std::string(a->Name()) == "joint" || FiniteNumbers(a->Value())) continue;
    const std::string rule =
        where + " " + a->Name() + " '" + UrdfErrors::Short(a->Value()) + "' is not a finite number";
    if (joint) errors.Joint(owner, rule);
    errors.Link(owner, rule);
  }
}

const char* NameOf(const TiXmlElement& element) {
  const char* name = element.Attribute("name");
  return name != nullptr ? name : "";
}

// The deepest nesting of elements in text, counted from its tags before any parser sees
// it: tinyxml recurses per level and slows with depth (200,000 levels crash it), while a
// URDF needs four.
int ElementDepth(const std::string& text) {
  int depth = 0, deepest = 0;
  for (std::size_t i = text.find('<'); i != std::string::npos; i = text.find('<', i + 1)) {
    const char next = i + 1 < text.size() ? text[i + 1] : '\0';
    if (next == '!' || next == '?') continue;  // comments, CDATA, declarations
    if (next == '/') {
      --depth;
      continue;
    }
    const std::size_t close = text.find('>', i);
    if (close != std::string::npos && close > i && text[close - 1] == '/') continue;  // <empty/>
    deepest = std::max(deepest, ++depth);
  }
  return deepest;
}

// Each link the child of at most one joint, and no link its own ancestor. Iterative and
// linear in the joints: each link's walk up stops at a link already known to be fine.
void CheckTree(const TiXmlElement& robot, const UrdfErrors& errors) {
  struct ParentJoint {
    std::string joint, parent;
  };
  std::map<std::string, ParentJoint> parent_of;  // child link -> its joint and parent link
  for (const TiXmlElement* joint = robot.FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const TiXmlElement* parent = joint->FirstChildElement("parent");
    const TiXmlElement* child = joint->FirstChildElement("child");
    const char* parent_link = parent != nullptr ? parent->Attribute("link") : nullptr;
    const char* child_link = child != nullptr ? child->Attribute("link") : nullptr;
    if (parent_link == nullptr || child_link == nullptr) continue;  // urdfdom names it
    const auto [it, inserted] = parent_of.insert({child_link, {NameOf(*joint), parent_link}});
    if (!inserted) {
      errors.Link(child_link, "is the child of two joints ('" + UrdfErrors::Short(it->second.joint) + "' and '" +
                                  UrdfErrors::Short(NameOf(*joint)) + "'): the URDF's links form a cycle, not a tree");
    }
  }
  enum class Walk { kOnPath, kFine };
  std::map<std::string, Walk> state;
  for (const auto& entry : parent_of) {
    std::vector<std::string> path;
    for (std::string link = entry.first;;) {
      const auto known = state.find(link);
      if (known != state.end() && known->second == Walk::kFine) break;
      if (known != state.end()) errors.Link(link, "is its own ancestor: the URDF's links form a cycle");
      state[link] = Walk::kOnPath;
      path.push_back(link);
      const auto up = parent_of.find(link);
      if (up == parent_of.end()) break;  // a root
      link = up->second.parent;
    }
    for (const std::string& link : path) state[link] = Walk::kFine;
  }
}

}  // namespace

void PrecheckUrdf(const std::string& text, const UrdfErrors& errors) {
  constexpr int kMaxDepth = 64;
  if (const int depth = ElementDepth(text); depth > kMaxDepth) {
    errors.File("XML nested " + std::to_string(depth) + " elements deep; a URDF may nest at most " +
                std::to_string(kMaxDepth));
  }
  TiXmlDocument document;
  document.Parse(text.c_str());
  if (document.Error()) {
    const std::string line = document.ErrorRow() > 0 ? "line " + std::to_string(document.ErrorRow()) + ": " : "";
    std::string description = document.ErrorDesc();
    if (!description.empty() && description.back() == '.') description.pop_back();
    errors.File("malformed XML (" + line + description + ")");
  }
  const TiXmlElement* robot = document.FirstChildElement("robot");
  if (robot == nullptr) errors.File("no <robot> element");
  CheckTree(*robot, errors);
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    for (const char* tag : {"origin", "axis", "limit", "mimic", "dynamics"}) {
      for (const TiXmlElement* e = joint->FirstChildElement(tag); e != nullptr; e = e->NextSiblingElement(tag)) {
        CheckAttributes(*e, tag, NameOf(*joint), true, errors);
      }
    }
  }
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    for (const TiXmlElement* inertial = link->FirstChildElement("inertial"); inertial != nullptr;
         inertial = inertial->NextSiblingElement("inertial")) {
      for (const char* tag : {"origin", "mass", "inertia"}) {
        for (const TiXmlElement* e = inertial->FirstChildElement(tag); e != nullptr; e = e->NextSiblingElement(tag)) {
          CheckAttributes(*e, std::string(tag) == "origin" ? "inertial origin" : tag, NameOf(*link), false, errors);
        }
      }
    }
  }
}

}  // namespace tstune
