#include "results/query/format.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace stancesweep::results::query {

Format parse_format(std::string_view name) {
  if (name == "table") return Format::Table;
  if (name == "csv") return Format::Csv;
  if (name == "json") return Format::Json;
  throw std::invalid_argument(fmt::format("unknown format '{}': use table, csv or json", name));
}

namespace {

// 63-bit ids (task_id) lose digits in readers that hold numbers as doubles
// (JavaScript, MATLAB, Excel): JSON and CSV give them as text.
bool is_identifier(const Column& c) { return c.kind == ColumnKind::Int64 && c.name.ends_with("_id"); }

std::string cell(const Column& c, std::size_t row) {
  switch (c.kind) {
    case ColumnKind::Float64: return fmt::format("{}", std::get<std::vector<double>>(c.values)[row]);
    case ColumnKind::Int64: return fmt::format("{}", std::get<std::vector<std::int64_t>>(c.values)[row]);
    case ColumnKind::Bool: return std::get<std::vector<std::int64_t>>(c.values)[row] ? "true" : "false";
    case ColumnKind::String: return std::get<std::vector<std::string>>(c.values)[row];
  }
  return {};
}

std::string csv_field(const std::string& text, bool always_quoted = false) {
  if (!always_quoted && text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) {
    if (ch == '"') quoted += '"';
    quoted += ch;
  }
  quoted += '"';
  return quoted;
}

std::string render_csv(const Table& table) {
  std::string out;
  auto line = [&](auto field_of, bool header) {
    for (std::size_t i = 0; i < table.columns().size(); ++i) {
      if (i > 0) out += ',';
      const Column& c = table.columns()[i];
      out += csv_field(field_of(c), !header && is_identifier(c));
    }
    out += "\n";
  };
  line([](const Column& c) { return c.name; }, true);
  for (std::size_t row = 0; row < table.rows(); ++row) line([row](const Column& c) { return cell(c, row); }, false);
  return out;
}

nlohmann::ordered_json json_value(const Column& c, std::size_t row) {
  switch (c.kind) {
    case ColumnKind::Float64: {
      double v = std::get<std::vector<double>>(c.values)[row];
      return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
    }
    case ColumnKind::Int64:
      if (is_identifier(c)) return cell(c, row);
      return std::get<std::vector<std::int64_t>>(c.values)[row];
    case ColumnKind::Bool: return std::get<std::vector<std::int64_t>>(c.values)[row] != 0;
    case ColumnKind::String: return std::get<std::vector<std::string>>(c.values)[row];
  }
  return nullptr;
}

std::string render_json(const Table& table) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (std::size_t row = 0; row < table.rows(); ++row) {
    nlohmann::ordered_json object = nlohmann::ordered_json::object();
    for (const Column& c : table.columns()) object[c.name] = json_value(c, row);
    rows.push_back(std::move(object));
  }
  // Error texts are cut at 512 bytes; replacing invalid UTF-8 keeps the output valid JSON.
  return rows.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

bool right_aligned(const Column& c) { return c.kind == ColumnKind::Float64 || c.kind == ColumnKind::Int64; }

// For a terminal: numbers to 6 significant digits (csv and json keep every digit).
std::string table_cell(const Column& c, std::size_t row) {
  if (c.kind == ColumnKind::Float64) return fmt::format("{:.6g}", std::get<std::vector<double>>(c.values)[row]);
  return cell(c, row);
}

std::string render_table(const Table& table) {
  std::vector<std::size_t> widths;
  for (const Column& c : table.columns()) {
    std::size_t width = c.name.size();
    for (std::size_t row = 0; row < table.rows(); ++row) width = std::max(width, table_cell(c, row).size());
    widths.push_back(width);
  }
  std::string out;
  auto line = [&](auto text_of) {
    std::string text;
    for (std::size_t i = 0; i < table.columns().size(); ++i) {
      const Column& c = table.columns()[i];
      std::string value = text_of(c);
      std::string padding(widths[i] - value.size(), ' ');
      if (i > 0) text += "  ";
      text += right_aligned(c) ? padding + value : value + padding;
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    out += text + "\n";
  };
  line([](const Column& c) { return c.name; });
  for (std::size_t row = 0; row < table.rows(); ++row) line([row](const Column& c) { return table_cell(c, row); });
  return out;
}

}  // namespace

std::string render(const Table& table, Format format) {
  switch (format) {
    case Format::Table: return render_table(table);
    case Format::Csv: return render_csv(table);
    case Format::Json: return render_json(table);
  }
  return {};
}

}  // namespace stancesweep::results::query
