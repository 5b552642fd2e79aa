#include "results/table.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <utility>

namespace stancesweep::results {

const char* to_string(ColumnKind kind) {
  switch (kind) {
    case ColumnKind::Float64: return "float64";
    case ColumnKind::Int64: return "int64";
    case ColumnKind::Bool: return "bool";
    case ColumnKind::String: return "string";
  }
  return "?";
}

std::string truncate_utf8(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  std::size_t end = max_bytes;
  // 0b10xxxxxx bytes continue a character; cutting before one would split it.
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return std::string(text.substr(0, end));
}

std::string join(const std::vector<std::string>& names, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += separator;
    out += names[i];
  }
  return out;
}

std::size_t Column::size() const {
  return std::visit([](const auto& v) { return v.size(); }, values);
}

Table::Table(std::string name) : name_(std::move(name)) {}

Column& Table::add_column(std::string name, ColumnKind kind, std::size_t rows) {
  Column c{std::move(name), kind, {}};
  switch (kind) {
    case ColumnKind::Float64: c.values = std::vector<double>(rows, std::nan("")); break;
    case ColumnKind::Int64:
    case ColumnKind::Bool: c.values = std::vector<std::int64_t>(rows, 0); break;
    case ColumnKind::String: c.values = std::vector<std::string>(rows); break;
  }
  return columns_.emplace_back(std::move(c));
}

std::size_t Table::rows() const { return columns_.empty() ? 0 : columns_.front().size(); }

std::vector<std::string> Table::column_names() const {
  std::vector<std::string> names;
  for (const Column& c : columns_) names.push_back(c.name);
  return names;
}

const Column* Table::find(std::string_view column) const {
  for (const Column& c : columns_)
    if (c.name == column) return &c;
  return nullptr;
}

const Column& Table::column(std::string_view column) const {
  if (const Column* c = find(column)) return *c;
  throw std::out_of_range(fmt::format("table {} has no column {}", name_, column));
}

Column& Table::column(std::string_view column) { return const_cast<Column&>(std::as_const(*this).column(column)); }

namespace {

template <typename T>
const std::vector<T>& values_as(const Column& c, const std::string& table) {
  if (const auto* v = std::get_if<std::vector<T>>(&c.values)) return *v;
  throw std::out_of_range(fmt::format("column {}.{} holds {} values", table, c.name, to_string(c.kind)));
}

}  // namespace

const std::vector<double>& Table::doubles(std::string_view c) const { return values_as<double>(column(c), name_); }
const std::vector<std::int64_t>& Table::ints(std::string_view c) const { return values_as<std::int64_t>(column(c), name_); }
const std::vector<std::string>& Table::strings(std::string_view c) const { return values_as<std::string>(column(c), name_); }
std::vector<double>& Table::doubles(std::string_view c) { return const_cast<std::vector<double>&>(std::as_const(*this).doubles(c)); }
std::vector<std::int64_t>& Table::ints(std::string_view c) {
  return const_cast<std::vector<std::int64_t>&>(std::as_const(*this).ints(c));
}
std::vector<std::string>& Table::strings(std::string_view c) {
  return const_cast<std::vector<std::string>&>(std::as_const(*this).strings(c));
}

Table Table::select(std::span<const std::size_t> rows, std::span<const std::string> column_names) const {
  Table out(name_);
  for (const std::string& name : column_names) {
    const Column& source = column(name);
    Column& target = out.add_column(source.name, source.kind, 0);
    std::visit(
        [&](auto& into) {
          const auto& from = std::get<std::decay_t<decltype(into)>>(source.values);
          into.reserve(rows.size());
          for (std::size_t r : rows) into.push_back(from.at(r));
        },
        target.values);
  }
  return out;
}

void Table::assign_rows(std::span<const std::size_t> rows, const Table& values) {
  for (const Column& source : values.columns()) {
    Column& target = column(source.name);
    std::visit(
        [&](auto& into) {
          const auto& from = std::get<std::decay_t<decltype(into)>>(source.values);
          for (std::size_t i = 0; i < rows.size(); ++i) into.at(rows[i]) = from.at(i);
        },
        target.values);
  }
}

}  // namespace stancesweep::results
