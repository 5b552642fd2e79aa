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
// stage, so the cache lives at Topology stage, stamped with the q (and u) it
// holds: a stale entry is recognised whatever order Simbody calls us in.
void SpatialTransformMobilizer::realizeTopology(State& state) const {
  cache_ = state.allocateCacheEntry(subsystem_, Stage::Topology, new Value<Cache>());
}

// Modelling options (Euler angles or quaternions elsewhere in the tree) move
// our q and u within the State: find them again on next use.
void SpatialTransformMobilizer::realizeModel(State& state) const {
  Cache& c = cache(state);
  c.first_q = c.first_u = -1;
}

// We allocated the entry, so its type is known: no dynamic_cast (Value's
// downcast costs one in every call).
SpatialTransformMobilizer::Cache& SpatialTransformMobilizer::cache(const State& s) const {
  return static_cast<Value<Cache>&>(s.updCacheEntry(subsystem_, cache_)).upd();
}

const Real* SpatialTransformMobilizer::q_of(const State& s, Cache& c) const {
  if (c.first_q < 0) c.first_q = matter_->getMobilizedBody(mobod_).getFirstQIndex(s);
  return &s.getQ()[c.first_q];
}

const Real* SpatialTransformMobilizer::u_of(const State& s, Cache& c) const {
  if (c.first_u < 0) c.first_u = matter_->getMobilizedBody(mobod_).getFirstUIndex(s);
  return &s.getU()[c.first_u];
}

bool SpatialTransformMobilizer::same(const std::array<double, 6>& stamp, const Real* values) const {
  for (int i = 0; i < nu_; ++i)
    if (stamp[i] != values[i]) return false;
  return true;
}

void SpatialTransformMobilizer::kinematics_from_q(const Real* q, Kinematics& kin) const {
  double value[6];
  for (int k = 0; k < 6; ++k) {
    const Axis& a = axes_[k];
    if (a.coordinate < 0) {
      value[k] = a.function.value(0.0);
      kin.slope[k] = kin.curvature[k] = 0.0;
      continue;
    }
    const model::FunctionValue v = a.function.evaluate(q[a.coordinate]);
    value[k] = v.f;
    kin.slope[k] = v.df;
    kin.curvature[k] = v.ddf;
  }
  // Each rotation turns about its axis as the rotations before it left it.
  const Rotation R1(value[0], axes_[0].axis), R2(value[1], axes_[1].axis), R3(value[2], axes_[2].axis);
  kin.w[0] = Vec3(axes_[0].axis);
  kin.w[1] = R1 * Vec3(axes_[1].axis);
  kin.w[2] = R1 * (R2 * Vec3(axes_[2].axis));
  const Vec3 p = value[3] * Vec3(axes_[3].axis) + value[4] * Vec3(axes_[4].axis) + value[5] * Vec3(axes_[5].axis);
  kin.X_FM = Transform(R1 * R2 * R3, p);
  for (int i = 0; i < nu_; ++i) kin.h[i] = h_column(kin, i);
  std::copy(q, q + nu_, kin.q.begin());
  kin.valid = true;
}

const SpatialTransformMobilizer::Kinematics& SpatialTransformMobilizer::kinematics(const State& s, Cache& c) const {
  const Real* q = q_of(s, c);
  if (!(c.kinematics.valid && same(c.kinematics.q, q))) kinematics_from_q(q, c.kinematics);
  return c.kinematics;
}

const SpatialTransformMobilizer::Rates& SpatialTransformMobilizer::rates(const State& s) const {
  Cache& c = cache(s);
  const Real* q = q_of(s, c);
  const Real* u = u_of(s, c);
  Rates& cached = c.rates;
  if (cached.valid && same(cached.q, q) && same(cached.u, u)) return cached;
  const Kinematics& kin = kinematics(s, c);
  for (int i = 0; i < nu_; ++i) cached.hdot[i] = hdot_column(kin, u, i);
  std::copy(q, q + nu_, cached.q.begin());
  std::copy(u, u + nu_, cached.u.begin());
  cached.valid = true;
  return cached;
}

// Simbody calls this first while it realizes Position; the rest of that
// stage's work (H) then finds the kinematics cached. The cache is keyed by the
// q values, so filling it from any q (the State's or not) is correct.
Transform SpatialTransformMobilizer::calcMobilizerTransformFromQ(const State& s, int, const Real* q) const {
  Kinematics& kin = cache(s).kinematics;
  if (!(kin.valid && same(kin.q, q))) kinematics_from_q(q, kin);
  return kin.X_FM;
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
  const Kinematics& kin = kinematics(s, cache(s));
  SpatialVec V(Vec3(0), Vec3(0));
  for (int i = 0; i < nu; ++i) V += kin.h[i] * u[i];
  return V;
}

void SpatialTransformMobilizer::multiplyByHTranspose(const State& s, const SpatialVec& F, int nu, Real* f) const {
  const Kinematics& kin = kinematics(s, cache(s));
  for (int i = 0; i < nu; ++i) {
    const SpatialVec& h = kin.h[i];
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
