#pragma once
// Choosing rows and columns of a table for `stancesweep query`.
//
// --where takes comparisons joined by `and`:
//   muscle_model == "srs" and target_knee_stiffness >= 600
// A comparison is COLUMN OP VALUE with OP one of == != < <= > >=. VALUE is a
// number (integers compare exactly with integer columns), a quoted string
// ("..." or '...', backslash escapes the quote), true/false (bool columns),
// or nan (only with == and !=: NaN test). Text compares byte-wise.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "results/table.h"

namespace stancesweep::results::query {

enum class Comparison { Equal, NotEqual, Less, LessEqual, Greater, GreaterEqual };

struct Literal {
  enum class Kind { Number, Text, Boolean };
  Kind kind = Kind::Number;
  double number = 0.0;                  // Number (NaN for `nan`)
  std::optional<std::int64_t> integer;  // Number written as an integer
  std::string text;                     // Text
  bool boolean = false;                 // Boolean
  std::string spelling;                 // as written, for messages
};

struct Condition {
  std::string column;
  Comparison comparison = Comparison::Equal;
  Literal value;
  std::size_t position = 0;  // 1-based character of the column name
};

// Every condition must hold.
struct Filter {
  std::string expression;
  std::vector<Condition> conditions;
};

// InputError (key "--where") saying at which character what was expected.
Filter parse_where(std::string_view expression);

// The rows where the filter holds, ascending (all rows for a filter without
// conditions). InputError (key "--where") for a
// column the table does not have or a value of the wrong kind for its column.
std::vector<std::size_t> matching_rows(const Table& table, const Filter& filter);

// "a,b, c" -> those columns (all when empty). InputError (key "--columns") for
// an unknown name, listing the table's columns.
std::vector<std::string> choose_columns(const Table& table, std::string_view comma_separated);

}  // namespace stancesweep::results::query
