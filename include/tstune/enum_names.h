// One table of an enum's values and their names in files and messages, read both ways, in
// place of a hand-written switch and a chain of string comparisons for each enum (header
// only, below every layer, like errors.h).
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace tstune {

template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

// The name of value in table; every value of the enum must be in it.
template <typename Enum, std::size_t N>
const char* NameOf(const EnumName<Enum> (&table)[N], Enum value) {
  for (const EnumName<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "?";
}

// The value called name, or nothing.
template <typename Enum, std::size_t N>
std::optional<Enum> ValueOf(const EnumName<Enum> (&table)[N], const std::string& name) {
  for (const EnumName<Enum>& entry : table) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

// Sets *value to the value called name and returns true, or returns false.
template <typename Enum, std::size_t N>
bool ValueInto(const EnumName<Enum> (&table)[N], const std::string& name, Enum* value) {
  const std::optional<Enum> found = ValueOf(table, name);
  if (found) *value = *found;
  return found.has_value();
}

// "a", "b" or "c": the names a value may take, for a message.
template <typename Enum, std::size_t N>
std::string NamesOf(const EnumName<Enum> (&table)[N]) {
  std::string names;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) names += i + 1 == N ? " or " : ", ";
    names += std::string("\"") + table[i].name + "\"";
  }
  return names;
}

}  // namespace tstune
