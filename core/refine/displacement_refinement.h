#pragma once
// Adaptive refinement of the displacement axis of one configuration
// (docs/method.md, "Stability margins and refined overall stability").
//
// From the samples S(D) simulated so far it finds, per direction, the standing
// margin (largest |D| that still stands the full t_end, counting outwards from
// D = 0) and the fall-during-move margin (smallest |D| whose T <= 0), each as a
// bracket between two sampled displacements, and the overall stability over every
// sample (the time to fall interpolated between falls after the move by a
// monotone cubic in ln |D|) with an estimate of its remaining error: how much the
// samples, each left out in turn, change the interpolant.
// next_displacements() says where to simulate next so that both brackets shrink
// below margin_tolerance_m and the error estimate below os_tolerance_m.
// Everything is a function of the samples alone (no order, no history), and new
// displacements lie on a fixed lattice, so their task ids are reproducible.
#include <limits>
#include <span>
#include <vector>

namespace stancesweep::refine {

inline constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
// New displacements are multiples of this (m): far below any useful tolerance,
// far above the 1e-9 at which task ids tell displacements apart.
inline constexpr double kLattice_m = 1e-6;

struct Tolerances {
  double margin_m = 1e-3;  // width of each margin's bracket
  double os_m = 1e-4;      // estimated error of the refined overall stability (m)
};

// One simulated task.
struct Sample {
  double displacement_m = 0.0;
  double stability_index = 0.0;
  double time_to_fall_s = 0.0;
  bool fell = false;
};

// How a sample ended: stood until t_end, fell after the move (T > 0), fell during it (T <= 0).
enum class Outcome { Stands, FallsAfterMove, FallsDuringMove };
Outcome outcome_of(const Sample& s);

// A margin as a magnitude |D| (m) between two sampled magnitudes: the true
// margin lies in [lower_m, upper_m]. value_m is the sampled end that has the
// property (standing margin: lower_m, a |D| seen standing; fall margin:
// upper_m, a |D| seen falling during the move). NaN where not known: no sample
// with the property, or (upper_m = +inf) none beyond it.
struct Margin {
  double value_m = kUnknown;
  double lower_m = kUnknown;
  double upper_m = kUnknown;
  double width_m() const { return upper_m - lower_m; }
};

struct DirectionMargins {
  Margin standing;
  Margin fall;
};

struct Assessment {
  DirectionMargins forward;   // D >= 0
  DirectionMargins backward;  // D <= 0 (magnitudes)
  double overall_m = kUnknown;         // area under S(D) over every sample
  double error_estimate_m = kUnknown;  // estimated |overall_m - exact integral|
};

// `samples` in any order, finite displacements, each displacement once
// (std::invalid_argument otherwise); empty gives all NaN.
Assessment assess(std::span<const Sample> samples);

// True when both margins of both directions are bracketed to the tolerance (or
// cannot be bracketed within the samples' range) and the error estimate is within it.
bool converged(const Assessment& a, const Tolerances& tolerances);

// Displacements to simulate next, ascending, on the lattice, none of them in
// `tried` (the displacements already simulated, including failed ones, which
// are never proposed again). Empty when converged or when no interval can be
// split further on the lattice.
std::vector<double> next_displacements(std::span<const Sample> samples, std::span<const double> tried, const Tolerances& tolerances);

// The nearest multiple of kLattice_m.
double on_lattice(double displacement_m);

}  // namespace stancesweep::refine
