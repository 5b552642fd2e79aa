#include "runner/spec/did_you_mean.h"

#include <algorithm>
#include <numeric>

namespace stancesweep::spec {

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

// Up to a third of the typed length, at least 2: "integrater" finds "integrator",
// "size" does not become "dose".
std::size_t typo_budget(std::string_view typed) { return std::max<std::size_t>(2, typed.size() / 3); }

}  // namespace

std::optional<std::string> closest_match(std::string_view typed, const std::vector<std::string>& candidates) {
  for (const auto& c : candidates)
    if (c.size() > typed.size() && c.compare(0, typed.size(), typed) == 0 && c[typed.size()] == '_') return c;
  std::optional<std::string> best;
  std::size_t best_distance = typo_budget(typed) + 1;
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(typed, c);
    if (d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace stancesweep::spec
