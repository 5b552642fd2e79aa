#include "core/rig/rig_settings.h"

namespace stancesweep::rig {

std::vector<ContactSphereSpec> default_foot_spheres() {
  // Right foot, in the calcn_r / toes_r frames (x forward, y up, z lateral):
  // heel, first and fifth metatarsal heads, big toe. Bottoms sit near y = 0;
  // the rig then rests every sphere on one plane at the initial posture.
  const ContactSphereSpec right[] = {{"heel", "calcn", {0.020, 0.025, -0.005}, 0.025},
                                     {"forefoot_medial", "calcn", {0.170, 0.020, -0.025}, 0.020},
                                     {"forefoot_lateral", "calcn", {0.150, 0.020, 0.045}, 0.020},
                                     {"toe", "toes", {0.055, 0.020, -0.015}, 0.020}};
  std::vector<ContactSphereSpec> out;
  for (const char* side : {"_r", "_l"}) {
    const double mirror = side[1] == 'r' ? 1.0 : -1.0;  // the left foot mirrors z
    for (ContactSphereSpec s : right) {
      s.name += side;
      s.body += side;
      s.location_m[2] *= mirror;
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace stancesweep::rig
