#pragma once
// A Thelen 2003 muscle held at a fixed path length with zero path speed, and the exact
// first derivatives of its forces and stiffnesses with respect to its activation: the
// kernel of the joint stiffness (joint_stiffness.h) and of the static optimisation.
//
// Compliant tendon: the fibre-tendon equilibrium of core/muscle (solve_fiber_equilibrium,
// f_V = 1 at zero speed); rigid tendon: the tendon at its slack length
// (rigid_tendon_state). Values are core/muscle's exactly; the derivatives come from
// implicit differentiation of the equilibrium (docs/stiffness.md gives the formulas).
// Pure functions: safe from any thread.
#include <string>

#include "core/muscle/srs.h"
#include "core/muscle/thelen2003.h"

namespace stancesweep::stiffness {

enum class TendonMode { Compliant, Rigid };

// The muscle's state at the path length (core/muscle's ThelenState) and how it was found.
struct QuasiStaticState {
  muscle::ThelenState state;
  muscle::EquilibriumStatus status = muscle::EquilibriumStatus::Converged;  // always Converged when rigid
  std::string message;  // why the equilibrium failed; empty otherwise
  bool converged() const { return status != muscle::EquilibriumStatus::NotConverged; }
};

QuasiStaticState quasi_static_state(const muscle::ThelenParameters& p, double activation, double path_length_m,
                                    TendonMode tendon, const muscle::EquilibriumOptions& options = {});

// Each quantity as a muscle::CurvePoint whose slope is d value / d activation (per unit
// activation). The slope is with respect to the activation the muscle uses: zero when
// the given activation lies outside [minimum_activation, 1] (the muscle clamps it); at
// the bounds themselves it is the one-sided derivative from inside. While the fibre is
// clamped at its minimum length every slope is zero.
struct QuasiStaticMuscle {
  QuasiStaticState equilibrium;
  muscle::CurvePoint tendon_force_N;                         // F
  muscle::CurvePoint active_fiber_force_N;                   // f_M, along the fibre
  muscle::CurvePoint tendon_stiffness_N_per_m;               // k_T (+inf, slope 0, when rigid)
  muscle::CurvePoint hill_stiffness_N_per_m;                 // k_MT_hill: OpenSim's muscle stiffness
  muscle::CurvePoint srs_fiber_stiffness_N_per_m;            // k_M = gamma f_M / l_M_opt
  muscle::CurvePoint srs_musculotendon_stiffness_N_per_m;    // k_M k_T / (k_M + k_T); k_M when rigid
  const muscle::ThelenState& state() const { return equilibrium.state; }
};

QuasiStaticMuscle quasi_static_muscle(const muscle::ThelenParameters& p, double activation, double path_length_m,
                                      TendonMode tendon, double srs_gamma = muscle::kDefaultSrsGamma,
                                      const muscle::EquilibriumOptions& options = {});

}  // namespace stancesweep::stiffness
