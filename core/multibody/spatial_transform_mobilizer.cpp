#include "core/multibody/spatial_transform_mobilizer.h"

#include <algorithm>

namespace stancesweep::multibody {

using namespace SimTK;

namespace {
UnitVec3 unit(const model::Vec3& v) { return UnitVec3(Vec3(v[0], v[1], v[2])); }
}  // namespace

SpatialTransformMobilizer::SpatialTransformMobilizer(SimbodyMatterSubsystem& matter, const model::Joint& joint,
                                                     MobilizedBodyIndex mobod)
    : Implementation(matter, int(joint.coordinates.size()), int(joint.coordinates.size())),
      nu_(int(joint.coordinates.size())),
      matter_(&matter),
      subsystem_(matter.getMySubsystemIndex()),
      mobod_(mobod) {
  for (const model::TransformAxis& a : joint.spatial_transform)
    axes_.push_back({model::ScalarFunction(a.function), a.coordinates.empty() ? -1 : a.coordinates[0], unit(a.axis)});
}

// Simbody asks for H while it realizes Position, before the State reaches that
// stage, so the caches live at Topology stage, stamped with the q (and u) they
// hold: a stale entry is recognised whatever order Simbody calls us in.
void SpatialTransformMobilizer::realizeTopology(State& state) const {
  position_cache_ = state.allocateCacheEntry(subsystem_, Stage::Topology, new Value<Kinematics>());
  velocity_cache_ = state.allocateCacheEntry(subsystem_, Stage::Topology, new Value<Rates>());
}

const Real* SpatialTransformMobilizer::q_of(const State& s) const {
  return &s.getQ()[matter_->getMobilizedBody(mobod_).getFirstQIndex(s)];
}

const Real* SpatialTransformMobilizer::u_of(const State& s) const {
  return &s.getU()[matter_->getMobilizedBody(mobod_).getFirstUIndex(s)];
}

bool SpatialTransformMobilizer::same(const std::array<double, 6>& stamp, const Real* values) const {
  for (int i = 0; i < nu_; ++i)
    if (stamp[i] != values[i]) return false;
  return true;
}

double SpatialTransformMobilizer::axis_value(int k, const Real* q) const {
  const Axis& a = axes_[k];
  return a.function.value(a.coordinate < 0 ? 0.0 : q[a.coordinate]);
}

SpatialTransformMobilizer::Kinematics SpatialTransformMobilizer::kinematics_from_q(const Real* q) const {
  Kinematics kin;
  for (int k = 0; k < 6; ++k) {
    if (axes_[k].coordinate < 0) continue;
    model::FunctionValue v = axes_[k].function.evaluate(q[axes_[k].coordinate]);
    kin.slope[k] = v.df;
    kin.curvature[k] = v.ddf;
  }
  // Each rotation turns about its axis as the rotations before it left it.
  const Rotation R1(axis_value(0, q), axes_[0].axis);
  kin.w[0] = Vec3(axes_[0].axis);
  kin.w[1] = R1 * Vec3(axes_[1].axis);
  kin.w[2] = R1 * (Rotation(axis_value(1, q), axes_[1].axis) * Vec3(axes_[2].axis));
  return kin;
}

const SpatialTransformMobilizer::Kinematics& SpatialTransformMobilizer::kinematics(const State& s) const {
  Kinematics& cached = Value<Kinematics>::updDowncast(s.updCacheEntry(subsystem_, position_cache_)).upd();
  const Real* q = q_of(s);
  if (cached.valid && same(cached.q, q)) return cached;
  cached = kinematics_from_q(q);
  std::copy(q, q + nu_, cached.q.begin());
  cached.valid = true;
  return cached;
}

const SpatialTransformMobilizer::Rates& SpatialTransformMobilizer::rates(const State& s) const {
  Rates& cached = Value<Rates>::updDowncast(s.updCacheEntry(subsystem_, velocity_cache_)).upd();
  const Real* q = q_of(s);
  const Real* u = u_of(s);
  if (cached.valid && same(cached.q, q) && same(cached.u, u)) return cached;
  const Kinematics& kin = kinematics(s);
  for (int i = 0; i < nu_; ++i) cached.hdot[i] = hdot_column(kin, u, i);
  std::copy(q, q + nu_, cached.q.begin());
  std::copy(u, u + nu_, cached.u.begin());
  cached.valid = true;
  return cached;
}

Transform SpatialTransformMobilizer::calcMobilizerTransformFromQ(const State&, int, const Real* q) const {
  Rotation R = Rotation(axis_value(0, q), axes_[0].axis) * Rotation(axis_value(1, q), axes_[1].axis) *
               Rotation(axis_value(2, q), axes_[2].axis);
  Vec3 p = axis_value(3, q) * Vec3(axes_[3].axis) + axis_value(4, q) * Vec3(axes_[4].axis) +
           axis_value(5, q) * Vec3(axes_[5].axis);
  return Transform(R, p);
}

// Column i of H: the spatial velocity of M in F (angular, linear; in F) per unit u_i.
SpatialVec SpatialTransformMobilizer::h_column(const Kinematics& kin, int i) const {
  SpatialVec h(Vec3(0), Vec3(0));
  for (int k = 0; k < 3; ++k)
    if (axes_[k].coordinate == i) h[0] += kin.slope[k] * kin.w[k];
  for (int k = 3; k < 6; ++k)
    if (axes_[k].coordinate == i) h[1] += kin.slope[k] * Vec3(axes_[k].axis);
  return h;
}

std::array<double, 3> SpatialTransformMobilizer::rotation_rates(const Kinematics& kin, const Real* u) const {
  std::array<double, 3> rate{};
  for (int k = 0; k < 3; ++k) rate[k] = axes_[k].coordinate < 0 ? 0.0 : kin.slope[k] * u[axes_[k].coordinate];
  return rate;
}

// d/dt of column i: f'' u_i along the axis plus f' times the axis's own rotation
// (w2 turns with the first rotation, w3 with the first two).
SpatialVec SpatialTransformMobilizer::hdot_column(const Kinematics& kin, const Real* u, int i) const {
  const std::array<double, 3> rate = rotation_rates(kin, u);
  const Vec3 w_dot[3] = {Vec3(0), (rate[0] * kin.w[0]) % kin.w[1], (rate[0] * kin.w[0] + rate[1] * kin.w[1]) % kin.w[2]};
  SpatialVec hdot(Vec3(0), Vec3(0));
  for (int k = 0; k < 3; ++k)
    if (axes_[k].coordinate == i) hdot[0] += kin.curvature[k] * u[i] * kin.w[k] + kin.slope[k] * w_dot[k];
  for (int k = 3; k < 6; ++k)
    if (axes_[k].coordinate == i) hdot[1] += kin.curvature[k] * u[i] * Vec3(axes_[k].axis);
  return hdot;
}

SpatialVec SpatialTransformMobilizer::multiplyByHMatrix(const State& s, int nu, const Real* u) const {
  const Kinematics& kin = kinematics(s);
  SpatialVec V(Vec3(0), Vec3(0));
  for (int i = 0; i < nu; ++i) V += h_column(kin, i) * u[i];
  return V;
}

void SpatialTransformMobilizer::multiplyByHTranspose(const State& s, const SpatialVec& F, int nu, Real* f) const {
  const Kinematics& kin = kinematics(s);
  for (int i = 0; i < nu; ++i) {
    const SpatialVec h = h_column(kin, i);
    f[i] = ~h[0] * F[0] + ~h[1] * F[1];
  }
}

// HDot depends on the state's speeds (cached), not on the vector it multiplies.
SpatialVec SpatialTransformMobilizer::multiplyByHDotMatrix(const State& s, int nu, const Real* u) const {
  const Rates& r = rates(s);
  SpatialVec A(Vec3(0), Vec3(0));
  for (int i = 0; i < nu; ++i) A += r.hdot[i] * u[i];
  return A;
}

void SpatialTransformMobilizer::multiplyByHDotTranspose(const State& s, const SpatialVec& F, int nu, Real* f) const {
  const Rates& r = rates(s);
  for (int i = 0; i < nu; ++i) f[i] = ~r.hdot[i][0] * F[0] + ~r.hdot[i][1] * F[1];
}

}  // namespace stancesweep::multibody
