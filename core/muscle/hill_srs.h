#pragma once
// Short-range stiffness on the Hill muscle (De Groote, Allen and Ting 2017): over
// a short range of fibre stretch from the start, the fibre is a stiff spring
// (k_M = gamma f_M / l_M_opt, the srs model's) in series with the Thelen
// tendon; beyond it the muscle hands over to the Hill (Thelen 2003) force,
// which runs underneath throughout. Pure functions; docs/muscle-models.md
// gives the law and every choice made in it. Units SI; tensions positive when pulling.
#include "core/muscle/srs.h"
#include "core/muscle/thelen2003.h"

namespace stancesweep::muscle {

// The short range: fibre stretch, either way, over which the spring acts, as a
// fraction of the optimal fibre length.
inline constexpr double kShortRangeLimit = 0.01;
// The hand-over: the width beyond the limit over which the spring's tension
// blends smoothly into the Hill force, as a fraction of the optimal fibre length.
inline constexpr double kShortRangeHandOver = 0.005;

// One muscle's short-range spring, set from its Hill state at the start.
struct ShortRangeStiffness {
  double reference_length_m = 0.0;      // path length at the start
  double initial_force_N = 0.0;         // the Hill tendon force there
  double initial_active_force_N = 0.0;  // its active part along the tendon: a f_AL f_V F_max cos(phi)
  double initial_activation = 1.0;      // the (clamped) activation there
  double stiffness_N_per_m = 0.0;       // fibre spring k_M = gamma f_M / l_M_opt at that activation (the srs spring's)
  bool compliant_tendon = true;         // false: the tendon is rigid, the fibre takes the whole path stretch
  // Compliant tendon: the fibre spring's length along the path at the start,
  // path length minus the tendon length at which the tendon curve carries F_0.
  double initial_fiber_length_m = 0.0;
  double range_m = 0.0;              // kShortRangeLimit l_M_opt
  double hand_over_m = 0.0;          // kShortRangeHandOver l_M_opt
  double dissipation_s_per_m = 0.0;  // tension times (1 + d dl/dt), as the srs spring
};

// The spring of a Hill muscle at `path_length_m` in state `hill` (its force
// and active force there), with the srs model's gamma and dissipation.
ShortRangeStiffness short_range_from_hill(const ThelenParameters& p, const ThelenState& hill, double path_length_m,
                                          bool compliant_tendon, double gamma = kDefaultSrsGamma,
                                          double dissipation_s_per_m = 0.0);

// How much of the tension is the spring's at a fibre stretch: 1 within the
// range (|stretch| <= range_m), 0 beyond range_m + hand_over_m, a C1
// smoothstep between. slope = d weight / d fibre stretch (1/m).
CurvePoint short_range_weight(const ShortRangeStiffness& s, double fiber_stretch_m);

struct ShortRangeForce {
  double tension_N = 0.0;        // the spring's (fibre spring in series with the tendon)
  double fiber_stretch_m = 0.0;  // the fibre spring's length change since the start
  bool converged = true;         // the series solve met its 1e-9 N tolerance
};

// The spring at an activation (clamped, like the Hill muscle's): fibre force
// (F_0 + (r - 1) A_0 + r k_M stretch), r = a / a_0, in series with the tendon
// curve (compliant) or alone (rigid), times (1 + d dl/dt), never pushing.
// With the activation of the start (r = 1) the fibre force is F_0 + k_M stretch.
ShortRangeForce short_range_force(const ThelenParameters& p, const ShortRangeStiffness& s, double activation,
                                  double path_length_m, double lengthening_speed_m_per_s);

struct HillSrsForce {
  double tension_N = 0.0;
  double weight = 0.0;  // the spring's share
  double fiber_stretch_m = 0.0;
};

// The muscle's tension: w spring + (1 - w) Hill, w = short_range_weight of the
// spring's fibre stretch. A muscle without a spring (its fibre clamped at the
// start: no active force, k_M = 0) is the Hill muscle.
HillSrsForce hill_srs_force(const ThelenParameters& p, const ShortRangeStiffness& s, double activation,
                            double path_length_m, double lengthening_speed_m_per_s, double hill_tension_N);

}  // namespace stancesweep::muscle
