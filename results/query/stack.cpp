#include "results/query/stack.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/common/input_error.h"

namespace stancesweep::results::query {

namespace {

// The column's kind in the first table that has it; InputError on a conflict.
std::vector<std::pair<std::string, ColumnKind>> union_of_columns(const std::vector<std::pair<std::string, Table>>& labelled) {
  std::vector<std::pair<std::string, ColumnKind>> columns;
  std::vector<std::string> first_store;
  for (const auto& [label, table] : labelled)
    for (const Column& c : table.columns()) {
      if (c.name == kStoreColumn)
        throw InputError({label, 0, "--table"}, fmt::format("table {} already has a column named '{}'", table.name(), kStoreColumn));
      auto it = std::find_if(columns.begin(), columns.end(), [&](const auto& seen) { return seen.first == c.name; });
      if (it == columns.end()) {
        columns.emplace_back(c.name, c.kind);
        first_store.push_back(label);
      } else if (it->second != c.kind) {
        throw InputError({label, 0, "--table"},
                         fmt::format("column {} of table {} is {} here but {} in {}: these stores cannot be queried together", c.name,
                                     table.name(), to_string(c.kind), to_string(it->second),
                                     first_store[static_cast<std::size_t>(it - columns.begin())]));
      }
    }
  return columns;
}

void append(Column& to, const Column& from, std::size_t at) {
  std::visit(
      [&](auto& out) {
        const auto& in = std::get<std::decay_t<decltype(out)>>(from.values);
        std::copy(in.begin(), in.end(), out.begin() + static_cast<std::ptrdiff_t>(at));
      },
      to.values);
}

}  // namespace

Table stack_tables(const std::vector<std::pair<std::string, Table>>& labelled) {
  std::string name = labelled.empty() ? std::string() : labelled.front().second.name();
  std::size_t rows = 0;
  for (const auto& [label, table] : labelled) rows += table.rows();
  Table out(name);
  out.add_column(kStoreColumn, ColumnKind::String, rows);
  for (const auto& [column, kind] : union_of_columns(labelled)) out.add_column(column, kind, rows);
  std::vector<std::string>& store = out.strings(kStoreColumn);  // after the last add_column, which may move columns
  std::size_t at = 0;
  for (const auto& [label, table] : labelled) {
    std::fill_n(store.begin() + static_cast<std::ptrdiff_t>(at), table.rows(), label);
    for (const Column& c : table.columns()) append(out.column(c.name), c, at);
    at += table.rows();
  }
  return out;
}

}  // namespace stancesweep::results::query
