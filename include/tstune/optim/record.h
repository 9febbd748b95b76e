// A problem's part of one history record, in no file format: named numbers, whole numbers,
// lists, tables (lists of rows) and groups (named numbers). The problem writes it
// (Problem::Describe) and reads it back (Problem::Restore); the history file
// (tstune/io/history_file.h) stores it; the optimizers never look inside.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace tstune {

// A field that is missing from a record read back, or of another kind than asked for.
class RecordError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RecordFields {
  using Row = std::vector<double>;
  using Group = std::map<std::string, double>;

  std::map<std::string, double> numbers;
  std::map<std::string, long> integers;
  std::map<std::string, Row> lists;
  std::map<std::string, std::vector<Row>> tables;
  std::map<std::string, Group> groups;

  // True when any kind holds the name.
  bool Has(const std::string& name) const;
  // Each throws RecordError naming the field when it is absent or of another kind.
  double Number(const std::string& name) const;  // a number, or a whole number
  long Integer(const std::string& name) const;   // a whole number, or an integral number
  const Row& List(const std::string& name) const;
  std::vector<Row> Table(const std::string& name) const;  // an empty list reads as an empty table
  const Group& GroupOf(const std::string& name) const;

  bool operator==(const RecordFields& other) const;
  bool operator!=(const RecordFields& other) const { return !(*this == other); }
};

}  // namespace tstune
