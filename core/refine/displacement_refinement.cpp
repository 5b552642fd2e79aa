#include "core/refine/displacement_refinement.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/simulate/stability.h"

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

// Second divided difference of T over three samples, with T taken as a function of x(D): T''/2
// in that variable between them.
template <class X>
double second_difference(const Sample& a, const Sample& b, const Sample& c, X x) {
  double xa = x(a), xb = x(b), xc = x(c);
  double ab = (b.time_to_fall_s - a.time_to_fall_s) / (xb - xa);
  double bc = (c.time_to_fall_s - b.time_to_fall_s) / (xc - xb);
  return (bc - ab) / (xc - xa);
}

double linear_x(const Sample& s) { return s.displacement_m; }
double log_x(const Sample& s) { return std::log(std::abs(s.displacement_m)); }

// The integral of S over one interval between two samples and its estimated error.
struct Piece {
  double integral_m = 0.0;
  double error_m = 0.0;
};

// The largest |dS/dT| for T between t1 and t2: S = 1 - exp(-T^2) has its steepest slope, sqrt(2/e),
// at T = 1/sqrt(2).
double steepest_slope(double t1, double t2) {
  auto slope = [](double t) { return t > 0 && t < simulate::kStableHorizon_s ? 2.0 * t * std::exp(-t * t) : 0.0; };
  const double peak = 1.0 / std::sqrt(2.0);
  if (std::min(t1, t2) <= peak && peak <= std::max(t1, t2)) return slope(peak);
  return std::max(slope(t1), slope(t2));
}

// The integral over [a, b] of S(T(D)) with T interpolated linearly in D, or in ln |D| (a and b
// on one side of D = 0), by 5-point Gauss-Legendre: S(T) is smooth where both ends fall after
// the move, and the interpolation's error is what the estimate bounds.
double integral_of_interpolated(const Sample& a, const Sample& b, bool logarithmic) {
  static constexpr double kNodes[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640, 0.9061798459386640};
  static constexpr double kWeights[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891, 0.2369268850561891};
  double w = b.displacement_m - a.displacement_m, sum = 0.0;
  for (int k = 0; k < 5; ++k) {
    double d = a.displacement_m + 0.5 * w * (1.0 + kNodes[k]);
    double f = logarithmic ? std::log(d / a.displacement_m) / std::log(b.displacement_m / a.displacement_m) : (d - a.displacement_m) / w;
    sum += kWeights[k] * simulate::stability_index(a.time_to_fall_s + f * (b.time_to_fall_s - a.time_to_fall_s));
  }
  return 0.5 * w * sum;
}

// Over [s[i], s[i+1]] (docs/method.md): zero error between two samples that stand (S = 1) or fall
// during the move (S = 0), the trapezoid with the bound for a monotone S in between, w |dS| / 2,
// where the outcome changes. Between two falls after the move the time to fall is interpolated
// (S follows from it), linearly in D or, on one side of D = 0, linearly in ln |D|, whichever
// estimates the smaller error: near D = 0 a real model's T follows ln |D| (the slow escape above
// the standing margin), a corner a rule in D resolves only with points every few millimetres,
// and S = 1 - exp(-T^2) bends where T nears zero although T itself runs straight. The estimate
// is the interpolation's error from the curvature of T that a neighbouring third such sample
// shows, times the steepest dS/dT: in D, max|S'| w^3 |T''| / 12; in u = ln |D|, max|S'|
// |D|max du^3 |T_uu| / 12; the monotone bound while there is no third sample.
Piece interval_piece(const std::vector<Sample>& s, std::size_t i) {
  const Sample &a = s[i], &b = s[i + 1];
  Outcome oa = outcome_of(a), ob = outcome_of(b);
  double w = b.displacement_m - a.displacement_m;
  Piece trapezoid{0.5 * w * (a.stability_index + b.stability_index), 0.5 * w * std::abs(b.stability_index - a.stability_index)};
  if (oa != ob) return trapezoid;
  if (oa != Outcome::FallsAfterMove) return {trapezoid.integral_m, 0.0};
  auto falls_after = [&](std::size_t k) { return outcome_of(s[k]) == Outcome::FallsAfterMove; };
  auto one_side = [&](std::size_t from, std::size_t to) {
    return (s[from].displacement_m > 0 && s[to].displacement_m > 0) || (s[from].displacement_m < 0 && s[to].displacement_m < 0);
  };
  double linear = -1.0, logarithmic = one_side(i, i + 1) ? -1.0 : INFINITY;
  auto curvature = [&](std::size_t k) {
    linear = std::max(linear, std::abs(second_difference(s[k], s[k + 1], s[k + 2], linear_x)));
    logarithmic = one_side(k, k + 2) ? std::max(logarithmic, std::abs(second_difference(s[k], s[k + 1], s[k + 2], log_x))) : INFINITY;
  };
  if (i > 0 && falls_after(i - 1)) curvature(i - 1);
  if (i + 2 < s.size() && falls_after(i + 2)) curvature(i);
  if (linear < 0) return trapezoid;
  double slope = steepest_slope(a.time_to_fall_s, b.time_to_fall_s);
  Piece best{integral_of_interpolated(a, b, false), slope * w * w * w * linear / 6.0};
  if (std::isfinite(logarithmic)) {
    double du = std::abs(std::log(b.displacement_m / a.displacement_m));
    double x_hi = std::max(std::abs(a.displacement_m), std::abs(b.displacement_m));
    double error = slope * x_hi * du * du * du * logarithmic / 6.0;
    if (error < best.error_m) best = {integral_of_interpolated(a, b, true), error};
  }
  return best;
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


// Estimates of where the outcome changes inside a margin's bracket, from the times to fall of the
// samples around it (magnitudes). NaN where none is trusted; the bracket is then halved.
//
// Neither is trusted next to two samples closer than the tolerance on one side of the bracket:
// those are the two points of an earlier estimate that missed (both on one side), and estimating
// again from them could creep towards the change a tolerance per round; halving follows instead.
bool missed_before(const std::vector<Sample>& d, std::size_t a, std::size_t b, double tolerance_m) {
  return std::abs(std::abs(d[b].displacement_m) - std::abs(d[a].displacement_m)) < tolerance_m;
}

// The standing margin: beyond it the model falls ever later as |D| approaches it, T ~ c - tau
// ln(|D| - D_c) (a slow escape from a nearly balanced posture), and it stands once T reaches the
// standing end's T (t_end). With D_c taken at the bracket's lower end, the two falls nearest
// above it give tau and the |D| where T reaches t_end, which always lies inside the bracket.
double standing_change(const std::vector<Sample>& d, std::size_t run, double tolerance_m) {
  if (run == 0 || run + 1 >= d.size() || !d[run].fell || !d[run + 1].fell) return kUnknown;
  if (missed_before(d, run, run + 1, tolerance_m) || (run >= 2 && missed_before(d, run - 2, run - 1, tolerance_m))) return kUnknown;
  double lo = std::abs(d[run - 1].displacement_m), x1 = std::abs(d[run].displacement_m), x2 = std::abs(d[run + 1].displacement_m);
  double t_stand = d[run - 1].time_to_fall_s, t1 = d[run].time_to_fall_s, t2 = d[run + 1].time_to_fall_s;
  double tau = (t1 - t2) / std::log((x2 - lo) / (x1 - lo));
  if (!(tau > 0) || !(t_stand > t1)) return kUnknown;
  return lo + (x1 - lo) * std::exp(-(t_stand - t1) / tau);
}

// The fall-during-move margin: where T crosses zero, when T looks continuous and locally
// linear there. The lower end and the sample before it fall after the move, T drops across the
// bracket at most kSlopeRatio times as steeply as between those two (a steeper drop is a jump of
// T: just below the margin the model holds through the move and falls later, and no
// interpolation locates that), and the secant through the bracket's ends agrees within 0.45
// tolerance with the inverse quadratic interpolation through the three samples; the quadratic's
// zero is the estimate. Otherwise (T curved over a wide bracket) the bracket is halved first.
constexpr double kSlopeRatio = 3.0;
double fall_change(const std::vector<Sample>& d, std::size_t k, double tolerance_m) {
  if (k < 2 || outcome_of(d[k - 1]) != Outcome::FallsAfterMove || outcome_of(d[k - 2]) != Outcome::FallsAfterMove) return kUnknown;
  if (missed_before(d, k - 2, k - 1, tolerance_m) || (k + 1 < d.size() && missed_before(d, k, k + 1, tolerance_m))) return kUnknown;
  double x0 = std::abs(d[k - 2].displacement_m), x1 = std::abs(d[k - 1].displacement_m), x2 = std::abs(d[k].displacement_m);
  double t0 = d[k - 2].time_to_fall_s, t1 = d[k - 1].time_to_fall_s, t2 = d[k].time_to_fall_s;
  double across = (t2 - t1) / (x2 - x1), before = (t1 - t0) / (x1 - x0);
  if (!(across < 0) || !(before < 0) || across < kSlopeRatio * before) return kUnknown;
  double secant = x1 + t1 / (t1 - t2) * (x2 - x1);
  // x as a quadratic in T through the three samples (T strictly decreasing: distinct), at T = 0.
  double quadratic = x0 * (t1 * t2) / ((t0 - t1) * (t0 - t2)) + x1 * (t0 * t2) / ((t1 - t0) * (t1 - t2)) +
                     x2 * (t0 * t1) / ((t2 - t0) * (t2 - t1));
  return std::abs(quadratic - secant) < 0.45 * tolerance_m ? quadratic : kUnknown;
}

// Magnitudes at which to simulate next to shrink one margin's bracket [lower_m, upper_m] of a
// direction's samples `d` (by |D| ascending): the midpoint, or, with an estimate x of where the
// outcome changes, the two points x -/+ 0.45 tolerance (one of them when the bracket is
// narrower than 1.9 tolerances), so that a good estimate closes the bracket in one round.
std::vector<double> bracket_points(const std::vector<Sample>& d, const Margin& m, bool fall, double tolerance_m) {
  double lo = m.lower_m, hi = m.upper_m, w = hi - lo;
  double estimate = kUnknown;
  for (std::size_t k = 0; k < d.size(); ++k) {
    bool end = fall ? outcome_of(d[k]) == Outcome::FallsDuringMove : outcome_of(d[k]) != Outcome::Stands;
    if (!end) continue;
    estimate = fall ? fall_change(d, k, tolerance_m) : standing_change(d, k, tolerance_m);
    break;
  }
  if (!(estimate > lo && estimate < hi)) return {0.5 * (lo + hi)};
  if (w <= 1.9 * tolerance_m) return {std::clamp(estimate, hi - 0.95 * tolerance_m, lo + 0.95 * tolerance_m)};
  double half = 0.45 * tolerance_m, centre = std::clamp(estimate, lo + half, hi - half);
  return {centre - half, centre + half};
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
    Piece p = interval_piece(s, i);
    a.overall_m += p.integral_m;
    a.error_estimate_m += p.error_m;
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
  auto known = [&](double d) {
    return std::any_of(tried.begin(), tried.end(), [&](double x) { return std::abs(x - d) < kSameDisplacement_m; });
  };
  std::vector<double> next;
  // A point strictly inside (from, to), on the lattice, not simulated before.
  auto propose = [&](double d, double from, double to) {
    double m = on_lattice(d);
    if (m - from < 0.5 * kLattice_m || to - m < 0.5 * kLattice_m || known(m)) return;
    next.push_back(m);
  };
  for (bool forward : {true, false}) {
    std::vector<Sample> d = direction(s, forward);
    const DirectionMargins& dm = forward ? a.forward : a.backward;
    for (const Margin* m : {&dm.standing, &dm.fall}) {
      if (bracketed(*m, t.margin_m)) continue;
      double sign = forward ? 1.0 : -1.0;
      for (double x : bracket_points(d, *m, m == &dm.fall, t.margin_m)) {
        Interval i = signed_bracket(*m, forward);
        propose(sign * x, i.from_m, i.to_m);
      }
    }
  }
  const std::size_t for_margins = next.size();
  if (a.error_estimate_m > t.os_m) {
    // The largest errors first (ties from the left) until what is left is within the tolerance;
    // an interval a margin's points already split this round is not split again.
    std::vector<std::pair<double, std::size_t>> errors;
    for (std::size_t i = 0; i + 1 < s.size(); ++i) errors.emplace_back(interval_piece(s, i).error_m, i);
    std::stable_sort(errors.begin(), errors.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    double left = a.error_estimate_m;
    for (const auto& [error, i] : errors) {
      if (!(left > t.os_m)) break;
      left -= error;
      double from = s[i].displacement_m, to = s[i + 1].displacement_m;
      if (std::any_of(next.begin(), next.begin() + static_cast<long>(for_margins), [&](double x) { return x > from && x < to; })) continue;
      propose(0.5 * (from + to), from, to);
    }
  }
  std::sort(next.begin(), next.end());
  next.erase(std::unique(next.begin(), next.end(), [](double x, double y) { return std::abs(x - y) < kSameDisplacement_m; }), next.end());
  return next;
}

}  // namespace stancesweep::refine
