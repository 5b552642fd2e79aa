#include "results/query/select.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <functional>

#include "core/common/input_error.h"

namespace stancesweep::results::query {

namespace {

struct Token {
  enum class Kind { Word, Number, Text, Operator, End };
  Kind kind = Kind::End;
  std::string text;
  std::size_t position = 0;  // 1-based
};

class WhereError {
 public:
  explicit WhereError(std::string_view expression) : expression_(expression) {}
  [[noreturn]] void at(std::size_t position, const std::string& problem) const {
    throw InputError({"", 0, "--where"}, fmt::format("at character {} of '{}': {}", position, expression_, problem));
  }

 private:
  std::string expression_;
};

std::string describe(const Token& t) {
  if (t.kind == Token::Kind::End) return "the end of the expression";
  if (t.kind == Token::Kind::Text) return fmt::format("\"{}\"", t.text);
  return fmt::format("'{}'", t.text);
}

bool is_word_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

class Lexer {
 public:
  Lexer(std::string_view text, const WhereError& error) : text_(text), error_(error) {}

  Token next() {
    while (i_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[i_]))) ++i_;
    std::size_t start = i_;
    if (i_ == text_.size()) return {Token::Kind::End, "", start + 1};
    char c = text_[i_];
    if (is_word_start(c)) return take_while(Token::Kind::Word, is_word_char);
    if (is_digit(c) || c == '.' || ((c == '-' || c == '+') && i_ + 1 < text_.size() && (is_digit(text_[i_ + 1]) || text_[i_ + 1] == '.')))
      return number();
    if (c == '"' || c == '\'') return quoted(c);
    return comparison_operator();
  }

 private:
  template <typename Predicate>
  Token take_while(Token::Kind kind, Predicate keep) {
    std::size_t start = i_;
    while (i_ < text_.size() && keep(text_[i_])) ++i_;
    return {kind, std::string(text_.substr(start, i_ - start)), start + 1};
  }

  Token number() {
    std::size_t start = i_++;
    while (i_ < text_.size()) {
      char c = text_[i_];
      bool exponent_sign = (c == '-' || c == '+') && (text_[i_ - 1] == 'e' || text_[i_ - 1] == 'E');
      if (!(is_digit(c) || c == '.' || c == 'e' || c == 'E' || exponent_sign)) break;
      ++i_;
    }
    return {Token::Kind::Number, std::string(text_.substr(start, i_ - start)), start + 1};
  }

  Token quoted(char quote) {
    std::size_t start = i_++;
    std::string value;
    while (i_ < text_.size() && text_[i_] != quote) {
      if (text_[i_] == '\\' && i_ + 1 < text_.size()) ++i_;
      value += text_[i_++];
    }
    if (i_ == text_.size()) error_.at(start + 1, fmt::format("the string starting here has no closing {}", quote));
    ++i_;
    return {Token::Kind::Text, value, start + 1};
  }

  Token comparison_operator() {
    std::size_t start = i_;
    for (std::string_view op : {"==", "!=", "<=", ">=", "<", ">"}) {
      if (text_.substr(i_, op.size()) == op) {
        i_ += op.size();
        return {Token::Kind::Operator, std::string(op), start + 1};
      }
    }
    if (text_[i_] == '=') error_.at(start + 1, "'=' is not a comparison; use == to test equality");
    error_.at(start + 1, fmt::format("unexpected character '{}'", text_[i_]));
  }

  std::string_view text_;
  const WhereError& error_;
  std::size_t i_ = 0;
};

bool is_keyword(const std::string& word, std::string_view keyword) {
  if (word.size() != keyword.size()) return false;
  for (std::size_t i = 0; i < word.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(word[i])) != keyword[i]) return false;
  return true;
}

Comparison comparison_of(const std::string& op) {
  if (op == "==") return Comparison::Equal;
  if (op == "!=") return Comparison::NotEqual;
  if (op == "<") return Comparison::Less;
  if (op == "<=") return Comparison::LessEqual;
  if (op == ">") return Comparison::Greater;
  return Comparison::GreaterEqual;
}

Literal number_literal(const Token& t, const WhereError& error) {
  Literal value;
  value.spelling = t.text;
  const char* end = t.text.data() + t.text.size();
  auto [ptr, ec] = std::from_chars(t.text.data() + (t.text[0] == '+'), end, value.number);
  if (ec != std::errc() || ptr != end) error.at(t.position, fmt::format("'{}' is not a number", t.text));
  std::int64_t integer = 0;
  auto [iptr, iec] = std::from_chars(t.text.data() + (t.text[0] == '+'), end, integer);
  if (iec == std::errc() && iptr == end) value.integer = integer;
  return value;
}

Literal value_literal(const Token& t, const std::string& after, const WhereError& error) {
  Literal value;
  value.spelling = t.kind == Token::Kind::Text ? describe(t) : t.text;
  if (t.kind == Token::Kind::Number) return number_literal(t, error);
  if (t.kind == Token::Kind::Text) {
    value.kind = Literal::Kind::Text;
    value.text = t.text;
    return value;
  }
  if (t.kind == Token::Kind::Word && (is_keyword(t.text, "true") || is_keyword(t.text, "false"))) {
    value.kind = Literal::Kind::Boolean;
    value.boolean = is_keyword(t.text, "true");
    return value;
  }
  if (t.kind == Token::Kind::Word && is_keyword(t.text, "nan")) {
    value.number = std::nan("");
    return value;
  }
  error.at(t.position, fmt::format("expected a value (a number, a \"quoted string\", true, false or nan) after '{}', found {}", after,
                                   describe(t)));
}

Condition parse_condition(Lexer& lexer, const Token& column, const WhereError& error) {
  if (column.kind != Token::Kind::Word || is_keyword(column.text, "and"))
    error.at(column.position, fmt::format("expected a column name, found {}", describe(column)));
  Token op = lexer.next();
  if (op.kind != Token::Kind::Operator)
    error.at(op.position, fmt::format("expected a comparison operator (==, !=, <, <=, >, >=) after '{}', found {}", column.text,
                                      describe(op)));
  Token value = lexer.next();
  Condition condition{column.text, comparison_of(op.text), value_literal(value, op.text, error), column.position};
  bool ordering = condition.comparison != Comparison::Equal && condition.comparison != Comparison::NotEqual;
  if (ordering && condition.value.kind == Literal::Kind::Number && std::isnan(condition.value.number))
    error.at(value.position, "nan can only be compared with == or !=");
  return condition;
}

}  // namespace

Filter parse_where(std::string_view expression) {
  WhereError error(expression);
  Lexer lexer(expression, error);
  Filter filter{std::string(expression), {}};
  Token t = lexer.next();
  if (t.kind == Token::Kind::End) error.at(t.position, "is empty; expected a comparison such as muscle_model == \"srs\"");
  while (true) {
    filter.conditions.push_back(parse_condition(lexer, t, error));
    Token joiner = lexer.next();
    if (joiner.kind == Token::Kind::End) return filter;
    if (joiner.kind != Token::Kind::Word || !is_keyword(joiner.text, "and"))
      error.at(joiner.position, fmt::format("expected 'and' or the end of the expression, found {} (comparisons are joined by 'and' "
                                            "only)", describe(joiner)));
    t = lexer.next();
  }
}

namespace {

template <typename T>
bool compare(const T& a, Comparison c, const T& b) {
  switch (c) {
    case Comparison::Equal: return a == b;
    case Comparison::NotEqual: return a != b;
    case Comparison::Less: return a < b;
    case Comparison::LessEqual: return a <= b;
    case Comparison::Greater: return a > b;
    case Comparison::GreaterEqual: return a >= b;
  }
  return false;
}

using RowTest = std::function<bool(std::size_t)>;

RowTest number_test(const std::vector<double>& column, const Condition& c) {
  double value = c.value.number;
  if (std::isnan(value)) {
    bool want_nan = c.comparison == Comparison::Equal;
    return [&column, want_nan](std::size_t row) { return std::isnan(column[row]) == want_nan; };
  }
  return [&column, value, op = c.comparison](std::size_t row) { return compare(column[row], op, value); };
}

RowTest integer_test(const std::vector<std::int64_t>& column, const Condition& c) {
  if (c.value.integer)
    return [&column, value = *c.value.integer, op = c.comparison](std::size_t row) { return compare(column[row], op, value); };
  return [&column, value = c.value.number, op = c.comparison](std::size_t row) {
    return compare(static_cast<double>(column[row]), op, value);
  };
}

RowTest test_for(const Table& table, const Condition& c, const WhereError& error) {
  const Column* column = table.find(c.column);
  if (!column)
    error.at(c.position, fmt::format("the {} table has no column '{}'; its columns are {}", table.name(), c.column,
                                     join(table.column_names())));
  const Literal& v = c.value;
  switch (column->kind) {
    case ColumnKind::String:
      if (v.kind != Literal::Kind::Text)
        error.at(c.position, fmt::format("column '{}' holds text: write the value in quotes, e.g. {} == \"{}\"", c.column, c.column,
                                         v.spelling));
      return [&values = table.strings(c.column), text = v.text, op = c.comparison](std::size_t row) {
        return compare(values[row], op, text);
      };
    case ColumnKind::Bool:
      if (v.kind == Literal::Kind::Boolean)
        return [&values = table.ints(c.column), b = std::int64_t{v.boolean}, op = c.comparison](std::size_t row) {
          return compare(values[row], op, b);
        };
      if (v.kind != Literal::Kind::Number) error.at(c.position, fmt::format("column '{}' holds true/false", c.column));
      return integer_test(table.ints(c.column), c);
    case ColumnKind::Int64:
    case ColumnKind::Float64:
      if (v.kind != Literal::Kind::Number)
        error.at(c.position, fmt::format("column '{}' holds numbers, but {} is not a number", c.column, v.spelling));
      if (column->kind == ColumnKind::Int64) return integer_test(table.ints(c.column), c);
      return number_test(table.doubles(c.column), c);
  }
  return {};
}

}  // namespace

std::vector<std::size_t> matching_rows(const Table& table, const Filter& filter) {
  WhereError error(filter.expression);
  std::vector<RowTest> tests;
  for (const Condition& c : filter.conditions) tests.push_back(test_for(table, c, error));
  std::vector<std::size_t> rows;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    bool keep = true;
    for (const RowTest& test : tests) keep = keep && test(row);
    if (keep) rows.push_back(row);
  }
  return rows;
}

std::vector<std::string> choose_columns(const Table& table, std::string_view comma_separated) {
  std::vector<std::string> chosen;
  std::size_t start = 0;
  while (start <= comma_separated.size() && !comma_separated.empty()) {
    std::size_t end = std::min(comma_separated.find(',', start), comma_separated.size());
    std::string_view name = comma_separated.substr(start, end - start);
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.front()))) name.remove_prefix(1);
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.remove_suffix(1);
    if (!table.find(name))
      throw InputError({"", 0, "--columns"}, fmt::format("the {} table has no column '{}'; its columns are {}", table.name(), name,
                                                         join(table.column_names())));
    chosen.emplace_back(name);
    start = end + 1;
  }
  return chosen.empty() ? table.column_names() : chosen;
}

}  // namespace stancesweep::results::query
