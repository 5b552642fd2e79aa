#pragma once
// Reads the OpenSim reference CSV files (header row, comma separated).
#include <map>
#include <string>
#include <vector>

namespace stancesweep::test {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const;  // throws if absent
  double number(std::size_t row, const std::string& name) const;
  const std::string& text(std::size_t row, const std::string& name) const;
};

CsvTable read_csv(const std::string& path);

}  // namespace stancesweep::test
