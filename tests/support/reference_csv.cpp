#include "tests/support/reference_csv.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace stancesweep::test {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}
}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return int(i);
  throw std::runtime_error("reference CSV has no column " + name);
}

double CsvTable::number(std::size_t row, const std::string& name) const { return std::stod(rows.at(row).at(column(name))); }

const std::string& CsvTable::text(std::size_t row, const std::string& name) const { return rows.at(row).at(column(name)); }

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read reference file " + path);
  CsvTable t;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("empty reference file " + path);
  t.header = split(line);
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) t.rows.push_back(split(line));
  }
  return t;
}

}  // namespace stancesweep::test
