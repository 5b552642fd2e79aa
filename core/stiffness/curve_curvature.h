#pragma once
// Second derivatives of core/muscle's Thelen 2003 curves with respect to their own
// arguments (normalised fibre length, tendon strain). The exact activation
// derivatives of the quasi-static muscle (quasi_static_muscle.h) need them; the
// curves' values and first derivatives stay core/muscle's. Pure functions.
#include "core/muscle/thelen2003.h"

namespace stancesweep::stiffness {

// d^2 f_AL / d l~^2 of the Gaussian: f_AL (4 (l~ - 1)^2 / K^2 - 2 / K), K = KshapeActive.
double active_force_length_curvature(const muscle::ThelenParameters& p, double norm_fiber_length);

// d^2 f_PE / d l~^2: rate * f_PE' (rate = KshapePassive / FmaxMuscleStrain) above the
// optimal length, 0 at and below it (where core/muscle's curve is 0).
double passive_force_length_curvature(const muscle::ThelenParameters& p, double norm_fiber_length);

// d^2 f_SE / d e^2: (k_toe / e_toe) f_SE' in the exponential toe, 0 when slack and on the
// linear part (same region boundaries as muscle::tendon_force_strain).
double tendon_force_strain_curvature(const muscle::ThelenParameters& p, double tendon_strain);

}  // namespace stancesweep::stiffness
