#include "core/path/wrap_line.h"

#include "core/common/input_error.h"

namespace stancesweep::path {

WrapQuadrant parse_quadrant(const model::WrapObject& object) {
  const std::string& q = object.quadrant;
  if (q == "all") return {};
  bool negative = q.size() == 2 && q[0] == '-';
  bool positive = q.size() == 1 || (q.size() == 2 && q[0] == '+');
  char axis = q.empty() ? '?' : q.back();
  if ((negative || positive) && axis >= 'x' && axis <= 'z') return {axis - 'x', negative ? -1 : 1};
  throw InputError({object.where.file, object.where.line, "quadrant"},
                   "wrap object " + object.name + " has quadrant \"" + q + "\"; expected all, x, -x, y, -y, z or -z");
}

}  // namespace stancesweep::path
