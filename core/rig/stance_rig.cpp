#include "core/rig/stance_rig.h"

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/common/smooth_step.h"
#include "core/forces/bushing.h"
#include "core/forces/coordinate_limit.h"
#include "core/multibody/joint_transform.h"

namespace stancesweep::rig {

using namespace SimTK;

namespace {

constexpr double kPlatformMass_kg = 10.0;  // prescribed: its mass affects no result

InputError missing(const multibody::ModelSystem& ms, const std::string& what, const std::string& name) {
  return InputError({ms.model().source_file, 0, name}, fmt::format("the stance rig needs {} named {}", what, name));
}

int find_joint(const multibody::ModelSystem& ms, const std::string& name) {
  auto j = ms.model().find_joint(name);
  if (!j) throw missing(ms, "a joint", name);
  return *j;
}

int find_coordinate(const multibody::ModelSystem& ms, const std::string& name) {
  auto c = ms.model().find_coordinate(name);
  if (!c) throw missing(ms, "a coordinate", name);
  return *c;
}

MobilizedBodyIndex add_platform(multibody::ModelSystem& ms, const RigSection& settings, double duration_s,
                                const PlatformMotion*& motion) {
  const double side = settings.platform.size_m, t = settings.platform.thickness_m;
  // Body origin on the top surface; the plate hangs below it.
  MassProperties mass(kPlatformMass_kg, Vec3(0, -t / 2, 0),
                      UnitInertia::brick(side / 2, t / 2, side / 2).shiftFromCentroid(Vec3(0, t / 2, 0)));
  MobilizedBody::Slider platform(ms.matter().Ground(), Transform(), Body::Rigid(mass), Transform());
  auto* impl = new PlatformMotion(ms.matter().getMySubsystemIndex(), duration_s);
  Motion::Custom(platform, impl);  // the mobilized body owns the motion
  motion = impl;
  return platform.getMobilizedBodyIndex();
}

std::vector<forces::ContactSphere> foot_spheres(const multibody::ModelSystem& ms, const ContactSection& contact,
                                                 const std::vector<double>& posture) {
  const std::vector<ContactSphereSpec> specs = contact.spheres.empty() ? default_foot_spheres() : contact.spheres;
  const std::vector<Transform> X_GB = multibody::body_poses(ms.model(), posture);
  std::vector<forces::ContactSphere> out;
  std::vector<int> bodies;
  double lowest = Infinity;  // lowest sphere bottom at the posture, ground y
  for (const ContactSphereSpec& s : specs) {
    auto body = ms.model().find_body(s.body);
    if (!body) throw missing(ms, "a body", s.body);
    out.push_back({s.name, ms.mobod(*body), Vec3(s.location_m[0], s.location_m[1], s.location_m[2]), s.radius_m});
    bodies.push_back(*body);
    lowest = std::min(lowest, (X_GB[*body] * out.back().center_B)[1] - s.radius_m);
  }
  if (!contact.rest_on_plane) return out;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Transform& X = X_GB[bodies[i]];
    Vec3 center_G = X * out[i].center_B;
    center_G[1] = lowest + out[i].radius_m;
    out[i].center_B = ~X * center_G;
  }
  return out;
}

// Frames on parent and child that coincide when the joint is at `posture`.
void add_bushing(multibody::ModelSystem& ms, const std::string& joint_name, const BushingSpec& b,
                 const std::vector<double>& posture) {
  const model::Joint& joint = ms.model().joints[find_joint(ms, joint_name)];
  std::vector<double> q;
  for (int c : joint.coordinates) q.push_back(posture.at(c));
  const Transform X_PF = ms.frame_in_body(joint.parent_frame);
  const Transform X_C2 = ms.frame_in_body(joint.child_frame) * ~multibody::mobilizer_transform(joint, q);
  auto v6 = [](const std::array<double, 3>& rot, const std::array<double, 3>& trans) {
    return Vec6(rot[0], rot[1], rot[2], trans[0], trans[1], trans[2]);
  };
  ms.forces().add(new forces::Bushing(ms.matter(), ms.mobod(joint.parent_body), X_PF, ms.mobod(joint.child_body), X_C2,
                                      {v6(b.rotational_stiffness_Nm_per_rad, b.translational_stiffness_N_per_m),
                                       v6(b.rotational_damping_Nms_per_rad, b.translational_damping_Ns_per_m)}));
}

void add_limit(multibody::ModelSystem& ms, const std::string& coordinate, const LimitSpec& l) {
  int c = find_coordinate(ms, coordinate);
  // OpenSim's units: degrees for rotational coordinates, metres otherwise.
  const double w = ms.model().coordinates[c].motion == model::MotionType::Translational ? 1.0 : Pi / 180.0;
  forces::CoordinateLimitParameters p{w * l.upper_limit_deg, w * l.lower_limit_deg, l.upper_stiffness_Nm_per_deg / w,
                                      l.lower_stiffness_Nm_per_deg / w, l.damping_Nms_per_deg / w, w * l.transition_deg};
  const multibody::CoordinateSlot& slot = ms.slot(c);
  ms.forces().add(new forces::CoordinateLimit(ms.matter(), slot.mobod, slot.mobility, p));
}

}  // namespace

Vec3 PlatformMotion::profile(double displacement_m, double duration_s, double t) {
  SmoothStep s = smooth_step((t + duration_s) / duration_s);
  return {displacement_m * s.s, displacement_m * s.ds / duration_s, displacement_m * s.dds / (duration_s * duration_s)};
}

void PlatformMotion::realizeTopology(State& state) const {
  displacement_ = state.allocateDiscreteVariable(subsystem_, Stage::Instance, new Value<double>(0.0));
  duration_ = state.allocateDiscreteVariable(subsystem_, Stage::Instance, new Value<double>(duration_s_));
}

double PlatformMotion::displacement(const State& s) const {
  return Value<double>::downcast(s.getDiscreteVariable(subsystem_, displacement_)).get();
}

void PlatformMotion::set_displacement(State& s, double displacement_m) const {
  Value<double>::updDowncast(s.updDiscreteVariable(subsystem_, displacement_)).upd() = displacement_m;
}

double PlatformMotion::duration(const State& s) const {
  return Value<double>::downcast(s.getDiscreteVariable(subsystem_, duration_)).get();
}

void PlatformMotion::set_duration(State& s, double duration_s) const {
  Value<double>::updDowncast(s.updDiscreteVariable(subsystem_, duration_)).upd() = duration_s;
}

void PlatformMotion::calcPrescribedPosition(const State& s, int, Real* q) const {
  q[0] = profile(displacement(s), duration(s), s.getTime())[0];
}
void PlatformMotion::calcPrescribedPositionDot(const State& s, int, Real* qdot) const {
  qdot[0] = profile(displacement(s), duration(s), s.getTime())[1];
}
void PlatformMotion::calcPrescribedPositionDotDot(const State& s, int, Real* qdotdot) const {
  qdotdot[0] = profile(displacement(s), duration(s), s.getTime())[2];
}

StanceRig add_stance_rig(multibody::ModelSystem& ms, const RigSection& settings, const Anatomy& anatomy,
                         double perturbation_duration_s, const std::vector<double>& posture) {
  StanceRig rig;
  rig.platform = add_platform(ms, settings, perturbation_duration_s, rig.motion);
  const ContactSection& c = settings.contact;
  forces::HuntCrossleyParameters hc{c.stiffness, c.dissipation, c.static_friction, c.dynamic_friction, c.viscous_friction,
                                    c.transition_velocity};
  // Inside the half-space is below the platform's top surface: local x -> ground -y.
  auto* contact = new forces::SpherePlaneContact(ms.matter(), rig.platform, Transform(Rotation(-Pi / 2, ZAxis)),
                                                 foot_spheres(ms, c, posture), hc);
  rig.contact = ms.forces().add(contact);
  if (settings.knee_bushing.enabled)
    for (const std::string& j : anatomy.knee_joints) add_bushing(ms, j, settings.knee_bushing, posture);
  if (settings.back_bushing.enabled) add_bushing(ms, anatomy.back_joint, settings.back_bushing, posture);
  if (settings.knee_limit.enabled)
    for (const std::string& k : anatomy.knee_coordinates) add_limit(ms, k, settings.knee_limit);
  if (settings.lumbar_limit.enabled) add_limit(ms, anatomy.lumbar_extension, settings.lumbar_limit);
  return rig;
}

}  // namespace stancesweep::rig
