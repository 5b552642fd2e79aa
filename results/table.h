#pragma once
// A store table in memory: named, equal-length columns, exactly the shape of
// the HDF5 group it mirrors (one 1-D dataset per column, same names, same order).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace stancesweep::results {

// Bool columns hold 0/1 (uint8 on disk, int64 in memory).
enum class ColumnKind { Float64, Int64, Bool, String };

const char* to_string(ColumnKind kind);

// `text` cut to at most `max_bytes` without splitting a UTF-8 character.
std::string truncate_utf8(std::string_view text, std::size_t max_bytes);

// "a, b, c" (for messages listing names).
std::string join(const std::vector<std::string>& names, std::string_view separator = ", ");

using ColumnValues = std::variant<std::vector<double>, std::vector<std::int64_t>, std::vector<std::string>>;

struct Column {
  std::string name;
  ColumnKind kind = ColumnKind::Float64;
  ColumnValues values;

  std::size_t size() const;
};

class Table {
 public:
  explicit Table(std::string name = {});

  // New columns are filled with NaN, 0 or "" (`rows` values).
  Column& add_column(std::string name, ColumnKind kind, std::size_t rows);

  const std::string& name() const { return name_; }
  std::size_t rows() const;
  const std::vector<Column>& columns() const { return columns_; }
  std::vector<std::string> column_names() const;

  const Column* find(std::string_view column) const;
  // Throw std::out_of_range naming the table and column.
  const Column& column(std::string_view column) const;
  Column& column(std::string_view column);

  std::vector<double>& doubles(std::string_view column);
  const std::vector<double>& doubles(std::string_view column) const;
  std::vector<std::int64_t>& ints(std::string_view column);
  const std::vector<std::int64_t>& ints(std::string_view column) const;
  std::vector<std::string>& strings(std::string_view column);
  const std::vector<std::string>& strings(std::string_view column) const;

  // The listed rows of the listed columns, in the order given.
  Table select(std::span<const std::size_t> rows, std::span<const std::string> column_names) const;
  // Row i of every column of `values` goes to row rows[i] of the same-named column here.
  void assign_rows(std::span<const std::size_t> rows, const Table& values);

 private:
  std::string name_;
  std::vector<Column> columns_;
};

}  // namespace stancesweep::results
