#include "core/refine/displacement_refinement.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stancesweep::refine {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Displacements closer than this are the same task (runner/plan/plan.h).
constexpr double kSameDisplacement_m = 1e-9;

std::vector<Sample> sorted(std::span<const Sample> samples) {
  std::vector<Sample> s(samples.begin(), samples.end());
  for (const Sample& x : s)
    if (!std::isfinite(x.displacement_m)) throw std::invalid_argument("refinement: a displacement is not finite");
  std::sort(s.begin(), s.end(), [](const Sample& a, const Sample& b) { return a.displacement_m < b.displacement_m; });
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s[i].displacement_m - s[i - 1].displacement_m < kSameDisplacement_m)
      throw std::invalid_argument("refinement: a displacement is sampled twice");
  return s;
}

// One direction's samples, by |D| ascending (D = 0 belongs to both directions).
std::vector<Sample> direction(const std::vector<Sample>& s, bool forward) {
  std::vector<Sample> out;
  for (const Sample& x : s)
    if (forward ? x.displacement_m >= 0 : x.displacement_m <= 0) out.push_back(x);
  if (!forward) std::reverse(out.begin(), out.end());
  return out;
}

DirectionMargins margins_of(const std::vector<Sample>& d) {
  DirectionMargins m;
  // Standing: the run of standing samples outwards from the smallest |D|.
  std::size_t run = 0;
  while (run < d.size() && outcome_of(d[run]) == Outcome::Stands) ++run;
  if (run > 0) {
    m.standing.lower_m = m.standing.value_m = std::abs(d[run - 1].displacement_m);
    m.standing.upper_m = run < d.size() ? std::abs(d[run].displacement_m) : kInfinity;
  }
  // Fall during the move: the first such sample outwards, bracketed by the one before it.
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (outcome_of(d[k]) != Outcome::FallsDuringMove) continue;
    m.fall.upper_m = m.fall.value_m = std::abs(d[k].displacement_m);
    if (k > 0) m.fall.lower_m = std::abs(d[k - 1].displacement_m);
    else if (m.fall.upper_m == 0.0) m.fall.lower_m = 0.0;
    break;
  }
  return m;
}

double trapezoid(const Sample& a, const Sample& b) {
  return 0.5 * (b.displacement_m - a.displacement_m) * (a.stability_index + b.stability_index);
}

// Second divided difference of S over three samples: S''/2 between them.
double second_difference(const Sample& a, const Sample& b, const Sample& c) {
  double ab = (b.stability_index - a.stability_index) / (b.displacement_m - a.displacement_m);
  double bc = (c.stability_index - b.stability_index) / (c.displacement_m - b.displacement_m);
  return (bc - ab) / (c.displacement_m - a.displacement_m);
}

// Estimated trapezoid error over [s[i], s[i+1]] (docs/method.md): zero between two samples that
// stand (S = 1) or fall during the move (S = 0); for a change of outcome, the bound for a
// monotone S in between, w |dS| / 2; between two falls after the move, w^3 |S''| / 12 with S''
// from a neighbouring third such sample, or the monotone bound while there is none.
double interval_error(const std::vector<Sample>& s, std::size_t i) {
  const Sample &a = s[i], &b = s[i + 1];
  Outcome oa = outcome_of(a), ob = outcome_of(b);
  double w = b.displacement_m - a.displacement_m;
  double monotone = 0.5 * w * std::abs(b.stability_index - a.stability_index);
  if (oa != ob) return monotone;
  if (oa != Outcome::FallsAfterMove) return 0.0;
  double curvature = -1.0;
  if (i > 0 && outcome_of(s[i - 1]) == Outcome::FallsAfterMove) curvature = std::abs(second_difference(s[i - 1], a, b));
  if (i + 2 < s.size() && outcome_of(s[i + 2]) == Outcome::FallsAfterMove)
    curvature = std::max(curvature, std::abs(second_difference(a, b, s[i + 2])));
  return curvature < 0 ? monotone : w * w * w * curvature / 6.0;
}

bool refinable(const Margin& m) { return std::isfinite(m.lower_m) && std::isfinite(m.upper_m); }
bool bracketed(const Margin& m, double tolerance_m) { return !refinable(m) || m.width_m() <= tolerance_m; }

struct Interval {
  double from_m, to_m;
};

// The signed interval between a direction's bracket ends.
Interval signed_bracket(const Margin& m, bool forward) {
  return forward ? Interval{m.lower_m, m.upper_m} : Interval{-m.upper_m, -m.lower_m};
}

}  // namespace

Outcome outcome_of(const Sample& s) {
  if (!s.fell) return Outcome::Stands;
  return s.time_to_fall_s <= 0 ? Outcome::FallsDuringMove : Outcome::FallsAfterMove;
}

// Dividing the whole number of micrometres gives the double nearest the decimal (0.05, not 0.049999999999999996).
double on_lattice(double displacement_m) { return std::round(displacement_m / kLattice_m) / (1.0 / kLattice_m); }

Assessment assess(std::span<const Sample> samples) {
  Assessment a;
  if (samples.empty()) return a;
  std::vector<Sample> s = sorted(samples);
  a.forward = margins_of(direction(s, true));
  a.backward = margins_of(direction(s, false));
  a.overall_m = a.error_estimate_m = 0.0;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    a.overall_m += trapezoid(s[i], s[i + 1]);
    a.error_estimate_m += interval_error(s, i);
  }
  return a;
}

bool converged(const Assessment& a, const Tolerances& t) {
  for (const DirectionMargins* d : {&a.forward, &a.backward})
    if (!bracketed(d->standing, t.margin_m) || !bracketed(d->fall, t.margin_m)) return false;
  return !(a.error_estimate_m > t.os_m);
}

std::vector<double> next_displacements(std::span<const Sample> samples, std::span<const double> tried, const Tolerances& t) {
  if (samples.empty()) return {};
  std::vector<Sample> s = sorted(samples);
  Assessment a = assess(s);
  std::vector<Interval> split;
  for (bool forward : {true, false}) {
    const DirectionMargins& d = forward ? a.forward : a.backward;
    for (const Margin* m : {&d.standing, &d.fall})
      if (!bracketed(*m, t.margin_m)) split.push_back(signed_bracket(*m, forward));
  }
  if (a.error_estimate_m > t.os_m) {
    // The largest errors first (ties from the left) until what is left is within the tolerance.
    std::vector<std::pair<double, std::size_t>> errors;
    for (std::size_t i = 0; i + 1 < s.size(); ++i) errors.emplace_back(interval_error(s, i), i);
    std::stable_sort(errors.begin(), errors.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    double left = a.error_estimate_m;
    for (const auto& [error, i] : errors) {
      if (!(left > t.os_m)) break;
      split.push_back({s[i].displacement_m, s[i + 1].displacement_m});
      left -= error;
    }
  }
  auto known = [&](double d) {
    return std::any_of(tried.begin(), tried.end(), [&](double x) { return std::abs(x - d) < kSameDisplacement_m; });
  };
  std::vector<double> next;
  for (const Interval& i : split) {
    double m = on_lattice(0.5 * (i.from_m + i.to_m));
    if (m - i.from_m < 0.5 * kLattice_m || i.to_m - m < 0.5 * kLattice_m || known(m)) continue;
    next.push_back(m);
  }
  std::sort(next.begin(), next.end());
  next.erase(std::unique(next.begin(), next.end(), [](double x, double y) { return std::abs(x - y) < kSameDisplacement_m; }), next.end());
  return next;
}

}  // namespace stancesweep::refine
