#include "tstune/optim/record.h"

#include <cmath>
#include <tuple>

namespace tstune {
namespace {

RecordError Missing(const std::string& name, const char* kind) {
  return RecordError("field \"" + name + "\" is missing or not " + kind);
}

}  // namespace

bool RecordFields::Has(const std::string& name) const {
  return numbers.count(name) || integers.count(name) || lists.count(name) || tables.count(name) || groups.count(name);
}

double RecordFields::Number(const std::string& name) const {
  if (const auto it = numbers.find(name); it != numbers.end()) return it->second;
  if (const auto it = integers.find(name); it != integers.end()) return static_cast<double>(it->second);
  throw Missing(name, "a number");
}

long RecordFields::Integer(const std::string& name) const {
  if (const auto it = integers.find(name); it != integers.end()) return it->second;
  if (const auto it = numbers.find(name);
      // Within long's range: a cast of a larger double is undefined.
      it != numbers.end() && std::abs(it->second) < 9.2e18 && it->second == std::floor(it->second)) {
    return static_cast<long>(it->second);
  }
  throw Missing(name, "a whole number");
}

const RecordFields::Row& RecordFields::List(const std::string& name) const {
  if (const auto it = lists.find(name); it != lists.end()) return it->second;
  // An empty list has no rows to tell a table from a list by.
  static const Row kEmpty;
  if (const auto it = tables.find(name); it != tables.end() && it->second.empty()) return kEmpty;
  throw Missing(name, "a list of numbers");
}

std::vector<RecordFields::Row> RecordFields::Table(const std::string& name) const {
  if (const auto it = tables.find(name); it != tables.end()) return it->second;
  if (const auto it = lists.find(name); it != lists.end() && it->second.empty()) return {};
  throw Missing(name, "a table of numbers");
}

const RecordFields::Group& RecordFields::GroupOf(const std::string& name) const {
  if (const auto it = groups.find(name); it != groups.end()) return it->second;
  throw Missing(name, "a group of named numbers");
}

bool RecordFields::operator==(const RecordFields& o) const {
  return std::tie(numbers, integers, lists, tables, groups) ==
         std::tie(o.numbers, o.integers, o.lists, o.tables, o.groups);
}

}  // namespace tstune
