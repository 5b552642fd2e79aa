#include "runner/cli/motion_file.h"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <sstream>

#include "core/common/input_error.h"

namespace stancesweep::cli {

namespace {

template <typename Separator>
void append_row(std::string& out, const std::vector<double>& row, Separator separator) {
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i > 0) out += separator;
    out += fmt::format("{:.17g}", row[i]);
  }
  out += "\n";
}

std::string joined_labels(const MotionTable& table, char separator) {
  std::string out;
  for (std::size_t i = 0; i < table.labels.size(); ++i) out += (i > 0 ? std::string(1, separator) : "") + table.labels[i];
  return out + "\n";
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  std::string field;
  while (in >> field) fields.push_back(field);
  return fields;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t start = s.find_first_not_of(" \t");
  return start == std::string::npos ? std::string() : s.substr(start);
}

// "key=value" header lines; OpenSim also writes "key = value".
bool header_value(const std::string& line, const std::string& key, std::string& value) {
  std::size_t eq = line.find('=');
  if (eq == std::string::npos || trimmed(line.substr(0, eq)) != key) return false;
  value = trimmed(line.substr(eq + 1));
  return true;
}

long header_count(const std::string& value, const std::string& source, int line, const char* key) {
  long n = 0;
  auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
  if (ec != std::errc() || ptr != value.data() + value.size() || n < 0)
    throw InputError({source, line, key}, fmt::format("expected a count, found '{}'", value));
  return n;
}

}  // namespace

std::string motion_text(const MotionTable& table) {
  std::string out = table.name + "\n";
  out += "version=1\n";
  out += fmt::format("nRows={}\n", table.rows.size());
  out += fmt::format("nColumns={}\n", table.labels.size());
  out += fmt::format("inDegrees={}\n", table.in_degrees ? "yes" : "no");
  out += "endheader\n";
  out += joined_labels(table, '\t');
  for (const std::vector<double>& row : table.rows) append_row(out, row, '\t');
  return out;
}

std::string motion_csv(const MotionTable& table) {
  std::string out = joined_labels(table, ',');
  for (const std::vector<double>& row : table.rows) append_row(out, row, ',');
  return out;
}

MotionTable read_motion_text(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  MotionTable table;
  long rows = -1, columns = -1;
  bool degrees_given = false;
  while (std::getline(in, line)) {
    ++number;
    line = trimmed(line);
    if (number == 1) {
      table.name = line;
      continue;
    }
    if (line == "endheader") break;
    std::string value;
    if (header_value(line, "nRows", value)) rows = header_count(value, source, number, "nRows");
    if (header_value(line, "nColumns", value)) columns = header_count(value, source, number, "nColumns");
    if (header_value(line, "inDegrees", value)) {
      if (value != "yes" && value != "no") throw InputError({source, number, "inDegrees"}, fmt::format("expected yes or no, found '{}'", value));
      table.in_degrees = value == "yes";
      degrees_given = true;
    }
  }
  if (line != "endheader") throw InputError({source, number, "endheader"}, "the header has no endheader line");
  if (rows < 0 || columns < 0 || !degrees_given)
    throw InputError({source, number, "endheader"}, "the header must give nRows, nColumns and inDegrees");
  if (!std::getline(in, line)) throw InputError({source, number + 1, ""}, "expected the row of column labels after endheader");
  ++number;
  table.labels = split_fields(line);
  if (long(table.labels.size()) != columns || table.labels.empty() || table.labels[0] != "time")
    throw InputError({source, number, "nColumns"},
                     fmt::format("the label row has {} labels (first '{}'); the header says nColumns={} and the first must be time",
                                 table.labels.size(), table.labels.empty() ? "" : table.labels[0], columns));
  while (std::getline(in, line)) {
    ++number;
    std::vector<std::string> fields = split_fields(line);
    if (fields.empty()) continue;
    if (fields.size() != table.labels.size())
      throw InputError({source, number, ""}, fmt::format("expected {} values, found {}", table.labels.size(), fields.size()));
    std::vector<double> row;
    for (const std::string& f : fields) {
      double v = 0.0;
      auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (ec != std::errc() || ptr != f.data() + f.size()) throw InputError({source, number, ""}, fmt::format("'{}' is not a number", f));
      row.push_back(v);
    }
    table.rows.push_back(std::move(row));
  }
  if (long(table.rows.size()) != rows)
    throw InputError({source, number, "nRows"}, fmt::format("the header says nRows={} but {} rows follow", rows, table.rows.size()));
  return table;
}

MotionTable read_motion_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, ""}, "cannot open the motion file");
  std::ostringstream text;
  text << in.rdbuf();
  return read_motion_text(text.str(), path);
}

}  // namespace stancesweep::cli
