#include "model/urdf_precheck.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include <tinyxml.h>

namespace tstune {
namespace {

// What is wrong with text as whitespace-separated numbers: "" when each is a finite
// double; a number that is a subnormal or rounds to 0 from one is "too small" (strtod says
// ERANGE for it as for an overflow), the rest "not a finite number".
std::string NumbersProblem(const char* text) {
  std::istringstream tokens(text);
  std::string token;
  while (tokens >> token) {
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || !std::isfinite(x)) return "is not a finite number";
    if (errno == ERANGE && std::abs(x) <= std::numeric_limits<double>::min()) {
      return "is too small for a double (below 2.2e-308 in magnitude; write 0 for none)";
    }
    if (errno == ERANGE) return "is not a finite number";
  }
  return "";
}

// The attributes of `element` are numbers, but for <mimic joint="...">: the elements
// below are those urdfdom reads numbers from.
void CheckAttributes(const TiXmlElement& element, const std::string& where, const std::string& owner, bool joint,
                     const UrdfErrors& errors) {
  for (const TiXmlAttribute* a = element.FirstAttribute(); a != nullptr; a = a->Next()) {
    if (std::string(a->Name()) == "joint") continue;
    const std::string problem = NumbersProblem(a->Value());
    if (problem.empty()) continue;
    const std::string rule = where + " " + a->Name() + " '" + UrdfErrors::Short(a->Value()) + "' " + problem;
    if (joint) errors.Joint(owner, rule);
    errors.Link(owner, rule);
  }
}

const char* NameOf(const TiXmlElement& element) {
  const char* name = element.Attribute("name");
  return name != nullptr ? name : "";
}

// The deepest nesting of elements in text, before any parser sees it: tinyxml recurses
// per level and slows with depth (200,000 levels crash it), while a URDF needs four. A
// tokenizer of XML's markup as tinyxml reads it, one pass, each character read a bounded
// number of times: comments and CDATA sections are skipped whole, so that a '<' or a
// closing tag in them counts for nothing; a start tag ends at the first '>' outside its
// quoted attribute values; processing instructions, declarations and a '<' that opens no
// name end at the first '>'. Malformed markup (an unterminated comment or tag) ends the
// count: the parser names it.
int ElementDepth(const std::string& text) {
  const std::size_t n = text.size();
  const auto starts = [&](std::size_t at, const char* with) { return text.compare(at, std::strlen(with), with) == 0; };
  // The position just past `end` from `from`, or n.
  const auto past = [&](std::size_t from, const char* end) {
    const std::size_t at = text.find(end, from);
    return at == std::string::npos ? n : at + std::strlen(end);
  };
  const auto name_start = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == ':'; };
  int depth = 0, deepest = 0;
  std::size_t i = text.find('<');
  while (i < n) {
    if (starts(i, "<!--")) {
      i = past(i + 4, "-->");
    } else if (starts(i, "<![CDATA[")) {
      i = past(i + 9, "]]>");
    } else if (starts(i, "</")) {  // an end tag; a stray one at the top opens nothing to close
      i = past(i + 2, ">");
      if (depth > 0) --depth;
    } else if (i + 1 < n && name_start(text[i + 1])) {  // a start or empty-element tag
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < n; ++j) {
        const char c = text[j];
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      if (j >= n) break;  // unterminated
      if (text[j - 1] != '/') deepest = std::max(deepest, ++depth);
      i = j + 1;
    } else {
      // <?...?>, <!DOCTYPE ...> and any other '<': tinyxml reads them to the first '>' as
      // one node (an internal DTD subset's contents are parsed as elements after it), so
      // they are skipped as far and no further.
      i = past(i + 1, ">");
    }
    if (i < n) i = text.find('<', i);
    if (i == std::string::npos) break;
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
