#pragma once
// OpenSim's CustomJoint as a Simbody custom mobilizer: three rotations about
// their axes in sequence (each axis carried by the rotations before it) and
// three translations along fixed axes of F, each a function of one coordinate,
// q' = u. It computes exactly what MobilizedBody::FunctionBased computes for
// these joints (tests compare the two) without its per-call heap allocations:
// position- and velocity-level quantities are cached in the State, stamped with
// the coordinates (and speeds) they were computed from.
#include <array>
#include <vector>

#include "core/common/simbody.h"
#include "core/model/functions.h"
#include "core/model/model.h"

namespace stancesweep::multibody {

class SpatialTransformMobilizer : public SimTK::MobilizedBody::Custom::Implementation {
 public:
  // `mobod` is the index the mobilized body will get (the matter's next one).
  SpatialTransformMobilizer(SimTK::SimbodyMatterSubsystem& matter, const model::Joint& joint,
                            SimTK::MobilizedBodyIndex mobod);

  Implementation* clone() const override { return new SpatialTransformMobilizer(*this); }
  SimTK::Transform calcMobilizerTransformFromQ(const SimTK::State& s, int nq, const SimTK::Real* q) const override;
  SimTK::SpatialVec multiplyByHMatrix(const SimTK::State& s, int nu, const SimTK::Real* u) const override;
  void multiplyByHTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu, SimTK::Real* f) const override;
  SimTK::SpatialVec multiplyByHDotMatrix(const SimTK::State& s, int nu, const SimTK::Real* u) const override;
  void multiplyByHDotTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu, SimTK::Real* f) const override;
  // Like FunctionBased, which leaves these to the caller: q and u are unchanged.
  void setQToFitTransform(const SimTK::State&, const SimTK::Transform&, int, SimTK::Real*) const override {}
  void setUToFitVelocity(const SimTK::State&, const SimTK::SpatialVec&, int, SimTK::Real*) const override {}
  void realizeTopology(SimTK::State& state) const override;
  void realizeModel(SimTK::State& state) const override;

 private:
  struct Axis {
    model::ScalarFunction function;
    int coordinate;  // index into the joint's coordinates, -1 for a constant
    SimTK::UnitVec3 axis;
  };
  // Position-level quantities, cached in the State.
  struct Kinematics {
    std::array<double, 6> q;  // the coordinates these were computed from
    bool valid = false;
    std::array<SimTK::Vec3, 3> w;    // rotation axes in F after the preceding rotations
    std::array<double, 6> slope{};   // df/dq of each axis
    std::array<double, 6> curvature{};  // d2f/dq2
    std::array<SimTK::SpatialVec, 6> h;  // the columns of H
    SimTK::Transform X_FM;               // the mobilizer transform
  };
  // Velocity-level: the columns of dH/dt at the state's speeds, cached too.
  struct Rates {
    std::array<double, 6> q, u;
    bool valid = false;
    std::array<SimTK::SpatialVec, 6> hdot;
  };
  // Both levels in one cache entry (one lookup per call), with where this
  // mobilizer's q and u start in the State: found on first use after every
  // realizeModel (which may change the layout) and kept until the next.
  struct Cache {
    int first_q = -1, first_u = -1;
    Kinematics kinematics;
    Rates rates;
  };
  Cache& cache(const SimTK::State& s) const;
  // Everything position-level at q, into `kin` (stamped with q).
  void kinematics_from_q(const SimTK::Real* q, Kinematics& kin) const;
  const Kinematics& kinematics(const SimTK::State& s, Cache& c) const;
  const Rates& rates(const SimTK::State& s) const;
  // Column i of H and of its time derivative (given speeds u).
  SimTK::SpatialVec h_column(const Kinematics& kin, int i) const;
  SimTK::SpatialVec hdot_column(const Kinematics& kin, const SimTK::Real* u, int i) const;
  std::array<double, 3> rotation_rates(const Kinematics& kin, const SimTK::Real* u) const;

  const SimTK::Real* q_of(const SimTK::State& s, Cache& c) const;
  const SimTK::Real* u_of(const SimTK::State& s, Cache& c) const;
  bool same(const std::array<double, 6>& stamp, const SimTK::Real* values) const;

  std::vector<Axis> axes_;  // 6: rotations then translations
  int nu_;
  const SimTK::SimbodyMatterSubsystem* matter_;
  SimTK::SubsystemIndex subsystem_;
  SimTK::MobilizedBodyIndex mobod_;
  // Assigned once while the topology is realized, before any simulation starts.
  mutable SimTK::CacheEntryIndex cache_;
};

}  // namespace stancesweep::multibody
