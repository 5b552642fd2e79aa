#include "core/optimize/standing_equilibrium.h"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <stdexcept>

#include "core/common/input_error.h"
#include "core/multibody/joint_transform.h"
#include "core/optimize/coordinate_newton.h"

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

// One leg of the lean: the coordinates it changes and the body that must stay flat.
struct Leg {
  int lean = -1;  // ankle flexion
  int roll = -1;  // subtalar; -1: none
  int foot = -1;  // model body index: the body the last of them moves (every body below turns with it)
};

std::vector<Leg> legs_of(const model::Model& m, const EquilibriumOptions& options) {
  if (options.lean_coordinates.empty()) throw std::invalid_argument("the lean at the ankles needs lean coordinates (the ankles)");
  if (!options.foot_roll_coordinates.empty() && options.foot_roll_coordinates.size() != options.lean_coordinates.size())
    throw std::invalid_argument(fmt::format("{} foot roll coordinates for {} lean coordinates: give one per leg or none",
                                            options.foot_roll_coordinates.size(), options.lean_coordinates.size()));
  auto check = [&](int c) {
    if (c < 0 || std::size_t(c) >= m.coordinates.size() || m.coordinates[c].joint < 0)
      throw std::invalid_argument(fmt::format("lean coordinate index {} is not a joint coordinate of the model", c));
    const model::Coordinate& coordinate = m.coordinates[c];
    if (coordinate.motion != model::MotionType::Rotational)
      throw InputError({m.source_file, 0, coordinate.name}, "the lean at the ankles turns rotational coordinates only");
    // A locked coordinate may move too: the lean solves the posture, and the
    // stance model locks its coordinates at their values in the solved posture
    // (StanceModelSettings::locked_q).
    return c;
  };
  std::vector<Leg> legs;
  for (std::size_t i = 0; i < options.lean_coordinates.size(); ++i) {
    Leg leg;
    leg.lean = check(options.lean_coordinates[i]);
    if (!options.foot_roll_coordinates.empty()) leg.roll = check(options.foot_roll_coordinates[i]);
    leg.foot = m.joints[m.coordinates[leg.roll >= 0 ? leg.roll : leg.lean].joint].child_body;
    legs.push_back(leg);
  }
  return legs;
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

double weight_of(const simulate::StanceModel& model) {
  const model::Vec3& g = model.system().model().gravity;
  return model.body_mass_kg() * std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
}

// The same and the COM's x offset from the BOS centroid, as the moment of the
// weight about the centroid (N m, like the tipping moments).
Eigen::Vector4d residual_with_com(const simulate::StanceModel& model, const Root& r, const std::vector<double>& q) {
  State s = rest_state(model, q);
  Vector f = gravity_and_contact_forces(model, s);
  const multibody::ModelSystem& ms = model.system();
  const double weight = weight_of(model);
  const double offset = model.com(s)[0] - simulate::hull_centroid(model.base_of_support(s))[0];
  return {f[ms.u_index(s, r.height)], f[ms.u_index(s, r.tilt)], f[ms.u_index(s, r.list)], weight * offset};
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
  out.com_offset_m = {out.com_m[0] - out.bos_centroid_m[0], out.com_m[2] - out.bos_centroid_m[1]};
  Vec3 weighted(0);
  for (const forces::SphereContact& c : model.rig().contact->contacts(s)) {
    out.total_normal_force_N += c.force_G[1];
    weighted += c.force_G[1] * c.point_G;
  }
  out.cop_m = out.total_normal_force_N > 0 ? weighted / out.total_normal_force_N : Vec3(NaN);
}

// Newton with a central-difference Jacobian on N smooth unknowns: exactness of
// the derivative only affects the convergence rate, not the answer. `nudge`
// adds to unknown k; `done` says whether a residual is small enough.
template <int N, class Point>
int newton(Point& x, Eigen::Matrix<double, N, 1>& f, const std::function<Eigen::Matrix<double, N, 1>(const Point&)>& residual_at,
           const std::function<void(Point&, int, double)>& nudge,
           const std::function<bool(const Eigen::Matrix<double, N, 1>&)>& done, int max_iterations) {
  using VectorN = Eigen::Matrix<double, N, 1>;
  f = residual_at(x);
  int iterations = 0;
  for (; iterations < max_iterations; ++iterations) {
    if (done(f)) break;
    Eigen::Matrix<double, N, N> J;
    for (int k = 0; k < N; ++k) {
      const double h = 1e-8;
      Point plus = x, minus = x;
      nudge(plus, k, h);
      nudge(minus, k, -h);
      J.col(k) = (residual_at(plus) - residual_at(minus)) / (2 * h);
    }
    VectorN step = J.fullPivLu().solve(-f);
    // Halve the step until the residual falls: contact forces are stiff.
    for (double scale = 1.0; scale > 1e-6; scale *= 0.5) {
      Point trial = x;
      for (int k = 0; k < N; ++k) nudge(trial, k, scale * step[k]);
      VectorN g = residual_at(trial);
      if (g.cwiseAbs().maxCoeff() < f.cwiseAbs().maxCoeff() || scale < 1e-5) {
        x = trial;
        f = g;
        break;
      }
    }
  }
  return iterations;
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

std::vector<int> foot_roll_coordinates(const model::Model& model, const std::vector<int>& lean_coordinates) {
  std::vector<int> out;
  for (int c : lean_coordinates) {
    const int body = model.joints.at(model.coordinates.at(c).joint).child_body;
    std::optional<int> below;
    for (const model::Joint& j : model.joints)
      if (j.parent_body == body && j.coordinates.size() == 1) below = j.coordinates[0];
    if (!below) return {};
    out.push_back(*below);
  }
  return out;
}

std::vector<double> lean_at_ankles(const simulate::StanceModel& model, const std::vector<double>& q, double lean_rad,
                                   const EquilibriumOptions& options, const std::vector<double>* feet_from) {
  const model::Model& m = model.system().model();
  const Root r = root_coordinates(model);
  const std::vector<Leg> legs = legs_of(m, options);
  const std::vector<Transform> before = multibody::body_poses(m, q);
  const std::vector<Transform> flat = feet_from ? multibody::body_poses(m, *feet_from) : before;
  std::vector<double> out = q;
  out[r.tilt] -= lean_rad;  // tilt turns the pelvis about the ground's z axis: negative is forward
  for (const Leg& leg : legs) {
    // The foot is flat while the direction that was vertical in it stays vertical:
    // its x (pitch) and z (roll) components in ground vanish; its yaw is free.
    const Vec3 up_F = ~flat[leg.foot].R() * Vec3(0, 1, 0);
    const int n = leg.roll >= 0 ? 2 : 1;
    const int unknown[2] = {leg.lean, leg.roll};
    auto tipped = [&](const std::vector<double>& x) {
      const Vec3 up_G = multibody::body_poses(m, x)[leg.foot].R() * up_F;
      return Eigen::Vector2d(up_G[0], n == 2 ? up_G[2] : 0.0);
    };
    out[leg.lean] += lean_rad;  // first guess: the ankle turns with the body
    const double tilt = solve_coordinates(out, unknown, n, tipped);
    if (!(tilt <= 1e-12))
      throw std::runtime_error(fmt::format("leaning {:.4g} rad at {}: its foot cannot be kept flat (tipped by {:.3g})",
                                           lean_rad, m.coordinates[leg.lean].name, tilt));
  }
  // Keep the feet where they were: the body turns about the ankles, not the pelvis.
  const std::vector<Transform> after = multibody::body_poses(m, out);
  Vec3 shift(0);
  for (const Leg& leg : legs) shift += before[leg.foot].p() - after[leg.foot].p();
  shift /= double(legs.size());
  out[r.forward] += shift[0];
  out[r.height] += shift[1];
  out[r.lateral] += shift[2];
  return out;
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
  auto root_done = [&](const auto& f) { return f.head(3).cwiseAbs().maxCoeff() <= options.tolerance; };
  if (!options.com_over_bos_centroid) {
    Eigen::Vector3d f;
    out.iterations = newton<3, std::vector<double>>(
        out.q, f, [&](const std::vector<double>& q) { return residual(model, r, q); },
        [&](std::vector<double>& q, int k, double d) { q[unknowns[k]] += d; },
        [&](const Eigen::Vector3d& g) { return bool(root_done(g)); }, options.max_iterations);
  } else {
    // The root's height, tilt and list as before, plus the lean; the residual is
    // taken at the leaned posture. The body leans at the nominal tilt and list
    // (there the rig rests every sphere on one horizontal plane), and then turns
    // as a whole by the solved tilt and list on the contact, feet included: tilt is
    // the root's outermost rotation, so each foot's orientation is the nominal one
    // turned about the vertical by the lean (a small yaw), then by the contact tilt.
    struct Point {
      std::vector<double> q;  // unleaned, the tilt and list of the contact
      double lean = 0.0;
    };
    auto leaned = [&](const Point& p) {
      std::vector<double> q = p.q;
      q[r.tilt] = nominal_q[r.tilt];
      q[r.list] = nominal_q[r.list];
      q = lean_at_ankles(model, q, p.lean, options);
      q[r.tilt] += p.q[r.tilt] - nominal_q[r.tilt];
      q[r.list] = p.q[r.list];
      return q;
    };
    legs_of(model.system().model(), options);  // bad options throw here, not as a failed lean below
    Point x{out.q, 0.0};
    const double weight = weight_of(model);
    Eigen::Vector4d f;
    try {
      out.iterations = newton<4, Point>(
          x, f, [&](const Point& p) { return residual_with_com(model, r, leaned(p)); },
          [&](Point& p, int k, double d) { k < 3 ? void(p.q[unknowns[k]] += d) : void(p.lean += d); },
          [&](const Eigen::Vector4d& g) { return root_done(g) && std::abs(g[3]) <= weight * options.com_tolerance_m; },
          options.max_iterations);
      out.lean_rad = x.lean;
      out.q = leaned(x);
    } catch (const std::runtime_error& e) {  // a lean the feet cannot follow flat
      out.message = fmt::format("standing equilibrium not found: {}", e.what());
      out.lean_rad = x.lean;
      describe(model, out);
      return out;
    }
  }
  // Tilt and list moved the feet a little: centre the base of support again. A
  // horizontal shift over the (unbounded) platform surface changes no force.
  center_on_platform(model, r, out.q);
  const Eigen::Vector3d f = residual(model, r, out.q);
  out.residual = f.cwiseAbs().maxCoeff();
  describe(model, out);
  out.converged = out.residual <= options.tolerance;
  if (!out.converged)
    out.message = fmt::format("standing equilibrium not found: root force residual {:.3g} after {} iterations",
                              out.residual, out.iterations);
  else if (options.com_over_bos_centroid && !(std::abs(out.com_offset_m[0]) <= options.com_tolerance_m)) {
    out.converged = false;
    out.message = fmt::format("standing equilibrium not found: the COM is {:.3g} m in front of the BOS centroid after {} "
                              "iterations of the lean at the ankles", out.com_offset_m[0], out.iterations);
  }
  out.tilt_change_rad = out.q[r.tilt] - nominal_q[r.tilt] + out.lean_rad;
  out.list_change_rad = out.q[r.list] - nominal_q[r.list];
  if (options.com_over_bos_centroid) {
    for (int c : options.lean_coordinates) out.lean_coordinate_changes_rad.push_back(out.q[c] - nominal_q[c]);
    for (int c : options.foot_roll_coordinates) out.lean_coordinate_changes_rad.push_back(out.q[c] - nominal_q[c]);
  }
  return out;
}

}  // namespace stancesweep::optimize
