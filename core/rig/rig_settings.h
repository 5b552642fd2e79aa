#pragma once
// Settings of the stance rig (method.md 2.1): the platform, foot contact,
// bushings and coordinate limits. Every field is a specification key
// ([rig] section, docs/specification.md) with the documented default here.
#include <array>
#include <string>
#include <vector>

namespace stancesweep::rig {

// [rig.platform]
struct PlatformSection {
  double size_m = 1.0;        // side of the square plate (reported, not a contact limit)
  double thickness_m = 0.02;

  bool operator==(const PlatformSection&) const = default;
};

// One contact sphere fixed to a body. [[rig.contact.spheres]]
struct ContactSphereSpec {
  std::string name;
  std::string body;
  std::array<double, 3> location_m{};  // in the body frame
  double radius_m = 0.02;

  bool operator==(const ContactSphereSpec&) const = default;
};

// [rig.contact]: Hunt-Crossley with friction; OpenSim's HuntCrossleyForce parameters.
struct ContactSection {
  std::vector<ContactSphereSpec> spheres;  // empty: default_foot_spheres()
  // Move each sphere along the vertical so that at the initial posture every
  // sphere's lowest point lies on one plane: the feet then rest flat on the platform.
  bool rest_on_plane = true;
  double stiffness = 1.0e8;                // Pa, OpenSim's "stiffness" (plane-strain modulus)
  double dissipation = 0.5;                // s/m
  double static_friction = 0.9;
  double dynamic_friction = 0.9;
  double viscous_friction = 0.6;           // s/m
  double transition_velocity = 0.1;        // m/s

  bool operator==(const ContactSection&) const = default;
};

// [rig.bushings.knee], [rig.bushings.back]. Neutral at the initial posture, so a
// bushing adds stiffness and damping but no force at the start.
struct BushingSpec {
  bool enabled = true;
  std::array<double, 3> rotational_stiffness_Nm_per_rad{};
  std::array<double, 3> rotational_damping_Nms_per_rad{};
  std::array<double, 3> translational_stiffness_N_per_m{};
  std::array<double, 3> translational_damping_Ns_per_m{};

  bool operator==(const BushingSpec&) const = default;
};

// [rig.limits.knee], [rig.limits.lumbar]: OpenSim CoordinateLimitForce semantics.
struct LimitSpec {
  bool enabled = true;
  double upper_limit_deg = 0.0;
  double lower_limit_deg = 0.0;
  double upper_stiffness_Nm_per_deg = 20.0;
  double lower_stiffness_Nm_per_deg = 20.0;
  double damping_Nms_per_deg = 0.25;
  double transition_deg = 10.0;

  bool operator==(const LimitSpec&) const = default;
};

struct RigSection {
  PlatformSection platform;
  ContactSection contact;
  BushingSpec knee_bushing{true, {10, 10, 10}, {0.5, 0.5, 0.5}, {}, {}};
  BushingSpec back_bushing{true, {50, 50, 10}, {1, 1, 0}, {}, {}};
  LimitSpec knee_limit{true, -5.0, -120.0, 20.0, 10.0, 0.25, 10.0};
  LimitSpec lumbar_limit{true, 25.0, -35.0, 20.0, 20.0, 0.25, 10.0};

  bool operator==(const RigSection&) const = default;
};

// Four spheres per foot on gait2354-style feet (bodies calcn_r/l and toes_r/l):
// heel, medial and lateral forefoot (metatarsal heads) and big toe. Positions
// are in the body frames; the left foot mirrors z. docs/rig.md shows them.
std::vector<ContactSphereSpec> default_foot_spheres();

}  // namespace stancesweep::rig
