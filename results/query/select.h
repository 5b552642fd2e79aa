#pragma once
// Choosing rows and columns of a table for `stancesweep query`.
//
// --where takes comparisons combined with `and`, `or` and parentheses (`and`
// binds tighter than `or`), e.g.
//   muscle_model == "srs" and (target_stiffness_Nm_per_rad >= 600 or is_base == true)
//   config_id in ("srs-k300", "hill-k300") and displacement not in (0)
// A comparison is COLUMN OP VALUE with OP one of == != < <= > >=, or COLUMN
// [not] in (VALUE, ...). VALUE is a number (integers compare exactly with
// integer columns), a quoted string ("..." or '...', backslash escapes the
// quote), true/false (bool columns), or nan (only with == and != and in: a NaN
// test). Text compares byte-wise. Keywords are case-insensitive.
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
  std::vector<Literal> set;  // COLUMN [not] in (...): equal to one of these (comparison is Equal or NotEqual)
  bool in_set = false;
  std::size_t position = 0;  // 1-based character of the column name
};

// A condition, or every child (All) or any child (Any) holding.
struct Expression {
  enum class Kind { Condition, All, Any };
  Kind kind = Kind::Condition;
  Condition condition;
  std::vector<Expression> children;
};

// No expression: every row.
struct Filter {
  std::string expression;
  std::optional<Expression> root;
};

// InputError (key "--where") saying at which character what was expected.
Filter parse_where(std::string_view expression);

// The rows where the filter holds, ascending (all rows for a filter without
// an expression). InputError (key "--where") for a
// column the table does not have or a value of the wrong kind for its column.
std::vector<std::size_t> matching_rows(const Table& table, const Filter& filter);

// "a,b, c" -> those columns (all when empty). InputError (key "--columns") for
// an unknown name, listing the table's columns.
std::vector<std::string> choose_columns(const Table& table, std::string_view comma_separated);

// --sort "COL[:asc|:desc],...": later keys order rows equal in the earlier
// ones; rows equal in every key keep their order. NaN sorts last either way.
struct SortKey {
  std::string column;
  bool descending = false;
};
// InputError (key "--sort") for an unknown column or direction.
std::vector<SortKey> parse_sort(const Table& table, std::string_view keys);
void sort_rows(const Table& table, const std::vector<SortKey>& keys, std::vector<std::size_t>& rows);

}  // namespace stancesweep::results::query
