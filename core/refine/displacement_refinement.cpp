#include "core/refine/displacement_refinement.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/refine/gauss_legendre.h"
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

// The variable T is interpolated in: ln |D| for a run of samples on one side of D = 0 (near
// D = 0 a real model's T follows ln |D|, the slow escape above the standing margin), D otherwise.
double position(const Sample& s, bool logarithmic) { return logarithmic ? std::log(std::abs(s.displacement_m)) : s.displacement_m; }

// The cubic Hermite interpolant of T between (x0, t0) and (x1, t1) with end slopes m0 and m1, at x.
double hermite(double x0, double x1, double t0, double t1, double m0, double m1, double x) {
  double h = x1 - x0, u = (x - x0) / h, u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * t0 + (u3 - 2 * u2 + u) * h * m0 + (-2 * u3 + 3 * u2) * t1 + (u3 - u2) * h * m1;
}

// Slopes dT/dx at nodes x (ascending, at least three) that keep the cubic Hermite interpolant
// monotone between monotone samples (Fritsch and Butland's weighted harmonic mean of the
// neighbouring secants, zero where they differ in sign; at the ends the parabola through the end
// three nodes, limited as Fritsch and Carlson limit it): T has no wiggle the samples do not show.
std::vector<double> monotone_slopes(std::span<const double> x, std::span<const double> t) {
  const std::size_t n = x.size();
  std::vector<double> h(n - 1), delta(n - 1), m(n);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = x[k + 1] - x[k];
    delta[k] = (t[k + 1] - t[k]) / h[k];
  }
  auto end = [](double h0, double h1, double d0, double d1) {
    double s = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (s * d0 <= 0) return 0.0;
    if (d0 * d1 < 0 && std::abs(s) > 3 * std::abs(d0)) return 3 * d0;
    return s;
  };
  m[0] = end(h[0], h[1], delta[0], delta[1]);
  m[n - 1] = end(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (delta[k - 1] * delta[k] <= 0) continue;
    double w1 = 2 * h[k] + h[k - 1], w2 = h[k] + 2 * h[k - 1];
    m[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
  }
  return m;
}

// The interpolant through nodes x, t (ascending; linear through two) at x_q, extrapolating
// linearly from the nearest two nodes outside them.
double interpolate(std::span<const double> x, std::span<const double> t, double xq) {
  const std::size_t n = x.size();
  auto linear = [&](std::size_t a) { return t[a] + (t[a + 1] - t[a]) / (x[a + 1] - x[a]) * (xq - x[a]); };
  if (xq <= x[0]) return linear(0);
  if (xq >= x[n - 1]) return linear(n - 2);
  if (n == 2) return linear(0);
  std::size_t k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), xq) - x.begin()) - 1;
  std::vector<double> m = monotone_slopes(x, t);
  return hermite(x[k], x[k + 1], t[k], t[k + 1], m[k], m[k + 1], xq);
}

// The integral over one interval (in |D|, m) of S(T) with T the cubic Hermite interpolant in x
// between the samples a and b (slopes m0, m1 in x), by 4 panels of 5-point Gauss-Legendre in x
// with the Jacobian d|D|/dx: the integrand is smooth in x, the rule's error far below any tolerance.
double integral_of_cubic(const Sample& a, const Sample& b, double m0, double m1, bool logarithmic) {
  const double x0 = position(a, logarithmic), x1 = position(b, logarithmic);
  return std::abs(gauss_legendre(x0, x1, 4, [&](double x) {
    double jacobian = logarithmic ? std::exp(x) : 1.0;
    return jacobian * simulate::stability_index(hermite(x0, x1, a.time_to_fall_s, b.time_to_fall_s, m0, m1, x));
  }));
}

// What the estimate takes of the leave-one-out miss (below), calibrated on the recorded gait2354
// profiles (tests/core/refine/recorded_profile_test.cpp, docs/performance.md): there the refined
// overall stability ends 3 to 8 times closer to the profile's integral than the estimate says.
constexpr double kMissShare = 0.25;

// The pieces of a run s[first..last] of neighbouring samples that all fall after the move
// (docs/method.md). T is interpolated by the monotone cubic in x through the run's samples. The
// error estimate of an interval is kMissShare w max|dS/dT| miss, with miss the larger of its
// ends' leave-one-out misses: how far a sample's T lies from the interpolant through the run's
// other samples, i.e. how much that sample changed the interpolant, a change further samples
// would make again where T is not yet resolved (a kink, a steep step, a wide interval) and not
// where it is. A run of two samples has no third to check against: the trapezoid, with the bound
// for a monotone S, w |dS| / 2 (so a grid without refinement keeps the trapezoid's value there).
void run_pieces(const std::vector<Sample>& s, std::size_t first, std::size_t last, std::vector<Piece>& out) {
  const bool logarithmic = (s[first].displacement_m > 0 && s[last].displacement_m > 0) ||
                           (s[first].displacement_m < 0 && s[last].displacement_m < 0);
  const bool reversed = logarithmic && s[first].displacement_m < 0;  // ln |D| falls as D rises
  std::vector<double> x, t;
  for (std::size_t k = first; k <= last; ++k) {
    x.push_back(position(s[k], logarithmic));
    t.push_back(s[k].time_to_fall_s);
  }
  if (reversed) {
    std::reverse(x.begin(), x.end());
    std::reverse(t.begin(), t.end());
  }
  const std::size_t n = x.size();
  if (n == 2) {
    const Sample &a = s[first], &b = s[last];
    out[first].error_m = 0.5 * (b.displacement_m - a.displacement_m) * std::abs(b.stability_index - a.stability_index);
    return;
  }
  std::vector<double> m = monotone_slopes(x, t), miss(n);
  for (std::size_t k = 0; k < n; ++k) {
    // The interpolant through the other samples at x[k] rests on their nearest two on each side
    // alone (a node's slope depends on its neighbours, an end's on the end three), so the run's
    // misses cost O(n), not O(n^2), on a study of many displacements.
    std::vector<double> xr, tr;
    for (std::size_t j = k < 2 ? 0 : k - 2; j < std::min(n, k + 3); ++j)
      if (j != k) {
        xr.push_back(x[j]);
        tr.push_back(t[j]);
      }
    miss[k] = std::abs(t[k] - interpolate(xr, tr, x[k]));
  }
  for (std::size_t i = first; i < last; ++i) {
    std::size_t ka = reversed ? last - i : i - first, kb = reversed ? ka - 1 : ka + 1;  // the nodes of s[i], s[i + 1]
    const Sample &a = s[i], &b = s[i + 1];
    double w = b.displacement_m - a.displacement_m;
    out[i] = {integral_of_cubic(a, b, m[ka], m[kb], logarithmic),
              kMissShare * w * steepest_slope(a.time_to_fall_s, b.time_to_fall_s) * std::max(miss[ka], miss[kb])};
  }
}

// Over each interval [s[i], s[i+1]] (docs/method.md): zero error between two samples that stand
// (S = 1) or fall during the move (S = 0), the trapezoid with the bound for a monotone S,
// w |dS| / 2, where the outcome changes, and between falls after the move the runs' cubics.
std::vector<Piece> pieces_of(const std::vector<Sample>& s) {
  std::vector<Piece> out(s.empty() ? 0 : s.size() - 1);
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    const Sample &a = s[i], &b = s[i + 1];
    double w = b.displacement_m - a.displacement_m;
    out[i] = {0.5 * w * (a.stability_index + b.stability_index),
              outcome_of(a) == outcome_of(b) ? 0.0 : 0.5 * w * std::abs(b.stability_index - a.stability_index)};
  }
  auto falls_after = [&](std::size_t k) { return outcome_of(s[k]) == Outcome::FallsAfterMove; };
  for (std::size_t i = 0; i < s.size();) {
    std::size_t j = i;
    while (falls_after(i) && j + 1 < s.size() && falls_after(j + 1)) ++j;
    if (j > i) run_pieces(s, i, j, out);
    i = j + 1;
  }
  return out;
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

namespace {

// The assessment of sorted, non-empty samples whose intervals' pieces are `pieces`.
Assessment assessment_of(const std::vector<Sample>& s, const std::vector<Piece>& pieces) {
  Assessment a;
  a.forward = margins_of(direction(s, true));
  a.backward = margins_of(direction(s, false));
  a.overall_m = a.error_estimate_m = 0.0;
  for (const Piece& p : pieces) {
    a.overall_m += p.integral_m;
    a.error_estimate_m += p.error_m;
  }
  return a;
}

}  // namespace

Assessment assess(std::span<const Sample> samples) {
  if (samples.empty()) return {};
  std::vector<Sample> s = sorted(samples);
  return assessment_of(s, pieces_of(s));
}

bool converged(const Assessment& a, const Tolerances& t) {
  for (const DirectionMargins* d : {&a.forward, &a.backward})
    if (!bracketed(d->standing, t.margin_m) || !bracketed(d->fall, t.margin_m)) return false;
  return !(a.error_estimate_m > t.os_m);
}

std::vector<double> next_displacements(std::span<const Sample> samples, std::span<const double> tried, const Tolerances& t) {
  if (samples.empty()) return {};
  std::vector<Sample> s = sorted(samples);
  const std::vector<Piece> pieces = pieces_of(s);
  const Assessment a = assessment_of(s, pieces);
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
    for (std::size_t i = 0; i < pieces.size(); ++i) errors.emplace_back(pieces[i].error_m, i);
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
