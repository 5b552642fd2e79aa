#include "core/optimize/standing_equilibrium.h"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <cmath>

#include "core/common/input_error.h"

namespace stancesweep::optimize {

using namespace SimTK;

namespace {

struct Root {
  int height, tilt, list, forward, lateral;  // model coordinate indices
};

Root root_coordinates(const simulate::StanceModel& model) {
  const model::Model& m = model.system().model();
  const rig::Anatomy& a = model.settings().anatomy;
  auto find = [&](const std::string& name) {
    auto c = m.find_coordinate(name);
    if (!c) throw InputError({m.source_file, 0, name}, "the standing equilibrium needs this root coordinate");
    return *c;
  };
  return {find(a.pelvis_height), find(a.pelvis_tilt), find(a.pelvis_list), find(a.pelvis_forward), find(a.pelvis_lateral)};
}

State rest_state(const simulate::StanceModel& model, const std::vector<double>& q) {
  const multibody::ModelSystem& ms = model.system();
  State s = ms.default_state();
  for (std::size_t c = 0; c < q.size(); ++c) ms.set_q(s, int(c), q[c]);
  ms.system().realize(s, Stage::Velocity);
  return s;
}

// Net generalized force on the three solved root coordinates.
Eigen::Vector3d residual(const simulate::StanceModel& model, const Root& r, const std::vector<double>& q) {
  State s = rest_state(model, q);
  Vector f = gravity_and_contact_forces(model, s);
  const multibody::ModelSystem& ms = model.system();
  return {f[ms.u_index(s, r.height)], f[ms.u_index(s, r.tilt)], f[ms.u_index(s, r.list)]};
}

// Lowest sphere bottom at the posture, to start with the feet just touching.
double lowest_sphere_bottom(const simulate::StanceModel& model, const std::vector<double>& q) {
  State s = rest_state(model, q);
  double lowest = Infinity;
  for (const forces::ContactSphere& sp : model.rig().contact->spheres())
    lowest = std::min(lowest, (model.system().matter().getMobilizedBody(sp.mobod).getBodyTransform(s) * sp.center_B)[1] -
                                  sp.radius_m);
  return lowest;
}

void center_on_platform(const simulate::StanceModel& model, const Root& r, std::vector<double>& q) {
  simulate::Point2 c = simulate::hull_centroid(model.base_of_support(rest_state(model, q)));
  q[r.forward] -= c[0];
  q[r.lateral] -= c[1];
}

void describe(const simulate::StanceModel& model, StandingEquilibrium& out) {
  State s = rest_state(model, out.q);
  out.com_m = model.com(s);
  out.bos_centroid_m = simulate::hull_centroid(model.base_of_support(s));
  Vec3 weighted(0);
  for (const forces::SphereContact& c : model.rig().contact->contacts(s)) {
    out.total_normal_force_N += c.force_G[1];
    weighted += c.force_G[1] * c.point_G;
  }
  out.cop_m = out.total_normal_force_N > 0 ? weighted / out.total_normal_force_N : Vec3(NaN);
}

}  // namespace

Vector gravity_and_contact_forces(const simulate::StanceModel& model, const State& s) {
  const multibody::ModelSystem& ms = model.system();
  Vector_<SpatialVec> body = ms.gravity_body_forces(s);
  Vector_<Vec3> particles;
  Vector mobility(s.getNU(), 0.0);
  model.rig().contact->calcForce(s, body, particles, mobility);
  Vector f;
  ms.matter().multiplyBySystemJacobianTranspose(s, body, f);
  return f + mobility;
}

StandingEquilibrium solve_standing_equilibrium(const simulate::StanceModel& model, const std::vector<double>& nominal_q,
                                               const EquilibriumOptions& options) {
  const Root r = root_coordinates(model);
  StandingEquilibrium out;
  out.q = nominal_q;
  center_on_platform(model, r, out.q);
  // Feet 0.1 mm into the platform (whose top is y = 0) to start in contact.
  out.q[r.height] -= lowest_sphere_bottom(model, out.q) + 1e-4;
  const int unknowns[3] = {r.height, r.tilt, r.list};
  Eigen::Vector3d f = residual(model, r, out.q);
  for (out.iterations = 0; out.iterations < options.max_iterations; ++out.iterations) {
    out.residual = f.cwiseAbs().maxCoeff();
    if (out.residual <= options.tolerance) break;
    // Newton with a central-difference Jacobian: three smooth unknowns, exactness
    // of the derivative only affects the convergence rate, not the answer.
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-8;
      std::vector<double> plus = out.q, minus = out.q;
      plus[unknowns[k]] += h;
      minus[unknowns[k]] -= h;
      J.col(k) = (residual(model, r, plus) - residual(model, r, minus)) / (2 * h);
    }
    Eigen::Vector3d step = J.fullPivLu().solve(-f);
    // Halve the step until the residual falls: contact forces are stiff.
    for (double scale = 1.0; scale > 1e-6; scale *= 0.5) {
      std::vector<double> trial = out.q;
      for (int k = 0; k < 3; ++k) trial[unknowns[k]] += scale * step[k];
      Eigen::Vector3d g = residual(model, r, trial);
      if (g.cwiseAbs().maxCoeff() < f.cwiseAbs().maxCoeff() || scale < 1e-5) {
        out.q = trial;
        f = g;
        break;
      }
    }
  }
  // Tilt and list moved the feet a little: centre the base of support again. A
  // horizontal shift over the (unbounded) platform surface changes no force.
  center_on_platform(model, r, out.q);
  f = residual(model, r, out.q);
  out.residual = f.cwiseAbs().maxCoeff();
  out.converged = out.residual <= options.tolerance;
  if (!out.converged)
    out.message = fmt::format("standing equilibrium not found: root force residual {:.3g} after {} iterations",
                              out.residual, out.iterations);
  out.tilt_change_rad = out.q[r.tilt] - nominal_q[r.tilt];
  out.list_change_rad = out.q[r.list] - nominal_q[r.list];
  describe(model, out);
  return out;
}

}  // namespace stancesweep::optimize
