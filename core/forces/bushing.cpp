#include "core/forces/bushing.h"

namespace stancesweep::forces {

using namespace SimTK;

namespace {

struct Frames {
  Transform X_GF, X_GM, X_FM;
  Vec3 p_BF_G, p_BM_G;  // frame origins from their body origins, in ground
};

Frames frames(const MobilizedBody& bf, const Transform& X_BF, const MobilizedBody& bm, const Transform& X_BM,
              const State& s) {
  Frames f;
  const Transform& X_GB1 = bf.getBodyTransform(s);
  const Transform& X_GB2 = bm.getBodyTransform(s);
  f.X_GF = X_GB1 * X_BF;
  f.X_GM = X_GB2 * X_BM;
  f.X_FM = ~f.X_GF * f.X_GM;
  f.p_BF_G = X_GB1.R() * X_BF.p();
  f.p_BM_G = X_GB2.R() * X_BM.p();
  return f;
}

Vec6 coordinates(const Frames& f) {
  const Vec3 angles = f.X_FM.R().convertRotationToBodyFixedXYZ();
  const Vec3& p = f.X_FM.p();
  return {angles[0], angles[1], angles[2], p[0], p[1], p[2]};
}

}  // namespace

Bushing::Deflection Bushing::deflection(const State& s) const {
  const MobilizedBody& bf = matter_.getMobilizedBody(body_f_);
  const MobilizedBody& bm = matter_.getMobilizedBody(body_m_);
  const Frames f = frames(bf, X_BF_, bm, X_BM_, s);
  Deflection d;
  d.q = coordinates(f);
  const SpatialVec& V1 = bf.getBodyVelocity(s);
  const SpatialVec& V2 = bm.getBodyVelocity(s);
  const Vec3 v_GF = V1[1] + V1[0] % f.p_BF_G;  // velocity of F's origin
  const Vec3 v_GM = V2[1] + V2[0] % f.p_BM_G;
  const Vec3 w_FM_G = V2[0] - V1[0];
  const Vec3 p_FM_G = f.X_GM.p() - f.X_GF.p();
  // Rate of the angles from the angular velocity in M; rate of p_FM seen in F.
  const Vec3 w_FM_M = ~f.X_GM.R() * w_FM_G;
  const Vec3 angle_rates = Rotation::calcNForBodyXYZInBodyFrame(Vec3(d.q[0], d.q[1], d.q[2])) * w_FM_M;
  const Vec3 p_rate = ~f.X_GF.R() * (v_GM - v_GF - V1[0] % p_FM_G);
  d.qdot = Vec6(angle_rates[0], angle_rates[1], angle_rates[2], p_rate[0], p_rate[1], p_rate[2]);
  return d;
}

void Bushing::calcForce(const State& s, Vector_<SpatialVec>& body_forces, Vector_<Vec3>&, Vector&) const {
  const MobilizedBody& bf = matter_.getMobilizedBody(body_f_);
  const MobilizedBody& bm = matter_.getMobilizedBody(body_m_);
  const Frames f = frames(bf, X_BF_, bm, X_BM_, s);
  const Deflection d = deflection(s);
  Vec6 g;
  for (int i = 0; i < 6; ++i) g[i] = -(p_.stiffness[i] * d.q[i] + p_.damping[i] * d.qdot[i]);
  // Power g . qdot = (~N g_rot) . w_FM_M + g_trans . (dp_FM/dt in F): a moment
  // ~N g_rot on M (expressed in M) and a force g_trans on M's origin (in F),
  // with equal and opposite loads on F's body at the same point.
  const Mat33 N = Rotation::calcNForBodyXYZInBodyFrame(Vec3(d.q[0], d.q[1], d.q[2]));
  const Vec3 moment_G = f.X_GM.R() * (~N * Vec3(g[0], g[1], g[2]));
  const Vec3 force_G = f.X_GF.R() * Vec3(g[3], g[4], g[5]);
  const Vec3 p_B1M_G = f.X_GM.p() - bf.getBodyTransform(s).p();  // M's origin from F's body origin
  body_forces[body_m_] += SpatialVec(moment_G + f.p_BM_G % force_G, force_G);
  body_forces[body_f_] -= SpatialVec(moment_G + p_B1M_G % force_G, force_G);
}

Real Bushing::calcPotentialEnergy(const State& s) const {
  const Frames f = frames(matter_.getMobilizedBody(body_f_), X_BF_, matter_.getMobilizedBody(body_m_), X_BM_, s);
  const Vec6 q = coordinates(f);
  Real energy = 0;
  for (int i = 0; i < 6; ++i) energy += 0.5 * p_.stiffness[i] * q[i] * q[i];
  return energy;
}

}  // namespace stancesweep::forces
