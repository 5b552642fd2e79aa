#include "core/stiffness/path_stiffness.h"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>

namespace stancesweep::stiffness {

using SimTK::Stage;
using SimTK::State;

namespace {

// Bisection steps enough to shrink any step of 1e-3 or less to rounding.
constexpr int kMaxBisections = 64;

State posed_copy(const multibody::ModelSystem& system, const State& state, int coordinate, double q) {
  State s = state;
  system.set_q(s, coordinate, q);
  system.system().realize(s, Stage::Position);
  return s;
}

PathKinematics kinematics(const multibody::ModelSystem& system, const path::MusclePath& path, const State& s,
                          int coordinate) {
  const path::WrappedPath g = path.geometry(s);
  PathKinematics k;
  k.length_m = g.length_m;
  k.moment_arm_m = path.moment_arms(s, g)[system.u_index(s, coordinate)];
  for (const path::PathVertex& v : g.vertices)
    if (v.source_point >= 0) k.active_points.push_back(v.source_point);
  return k;
}

std::vector<PathKinematics> all_kinematics(const multibody::ModelSystem& system,
                                           const std::vector<path::MusclePath>& paths, const State& s,
                                           int coordinate) {
  std::vector<PathKinematics> out;
  out.reserve(paths.size());
  for (const path::MusclePath& p : paths) out.push_back(kinematics(system, p, s, coordinate));
  return out;
}

bool point_active(const multibody::ModelSystem& system, const path::MusclePath& path, const State& state,
                  int coordinate, double q, int point) {
  const path::WrappedPath g = path.geometry(posed_copy(system, state, coordinate, q));
  return std::any_of(g.vertices.begin(), g.vertices.end(),
                     [point](const path::PathVertex& v) { return v.source_point == point; });
}

// Where the point's activity changes between lo and hi, asking the path itself (so the
// answer follows whatever range semantics core/path implements).
double locate_switch(const multibody::ModelSystem& system, const path::MusclePath& path, const State& state,
                     int coordinate, int point, double lo, double hi) {
  const bool active_at_lo = point_active(system, path, state, coordinate, lo, point);
  for (int i = 0; i < kMaxBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (point_active(system, path, state, coordinate, mid, point) == active_at_lo ? lo : hi) = mid;
  }
  return hi;
}

std::vector<int> switching_points(const PathKinematics& below, const PathKinematics& above) {
  std::vector<int> a = below.active_points, b = above.active_points, changed;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(changed));
  return changed;
}

const char* coordinate_unit(const model::Model& model, int coordinate) {
  return model.coordinates.at(coordinate).motion == model::MotionType::Translational ? "m" : "rad";
}

std::string switch_message(const model::Model& m, const PathsAroundCoordinate& around, const ConditionalSwitch& sw) {
  const model::PathPoint& point = m.muscles[sw.muscle].path.points[sw.point];
  const char* unit = coordinate_unit(m, around.coordinate);
  return fmt::format(
      "muscle {}: conditional path point {} (active for {} in [{}, {}] {}) switches at {} = {:.9f} {}, within the "
      "{:g} {} step of the query at {:.9f} {}; path length has a kink there, so the stiffness is undefined",
      m.muscles[sw.muscle].name, point.name, m.coordinates[point.coordinate].name, point.range_min, point.range_max,
      unit, m.coordinates[around.coordinate].name, sw.switch_at, unit, around.step, unit, around.q, unit);
}

}  // namespace

double PathsAroundCoordinate::moment_arm_derivative(int path) const {
  return (above[path].moment_arm_m - below[path].moment_arm_m) / (2.0 * step);
}

PathsAroundCoordinate sample_paths_around(const multibody::ModelSystem& system,
                                          const std::vector<path::MusclePath>& paths, const State& state,
                                          int coordinate, double step) {
  PathsAroundCoordinate around;
  around.coordinate = coordinate;
  around.q = system.q(state, coordinate);
  around.step = step;
  around.below = all_kinematics(system, paths, posed_copy(system, state, coordinate, around.q - step), coordinate);
  around.at = all_kinematics(system, paths, posed_copy(system, state, coordinate, around.q), coordinate);
  around.above = all_kinematics(system, paths, posed_copy(system, state, coordinate, around.q + step), coordinate);
  return around;
}

std::vector<ConditionalSwitch> conditional_switches(const multibody::ModelSystem& system,
                                                    const std::vector<path::MusclePath>& paths, const State& state,
                                                    const PathsAroundCoordinate& around) {
  std::vector<ConditionalSwitch> found;
  for (std::size_t i = 0; i < paths.size(); ++i)
    for (int point : switching_points(around.below[i], around.above[i])) {
      ConditionalSwitch sw;
      sw.path = int(i);
      sw.muscle = paths[i].muscle();
      sw.point = point;
      sw.switch_at = locate_switch(system, paths[i], state, around.coordinate, point, around.q - around.step,
                                   around.q + around.step);
      sw.message = switch_message(system.model(), around, sw);
      found.push_back(std::move(sw));
    }
  return found;
}

double analytical_path_contribution_Nm_per_rad(double moment_arm_m, double moment_arm_derivative_m_per_rad,
                                               double tension_N, double stiffness_N_per_m) {
  // tau = T r with r = -dl/dq, so -d tau/dq = -(dT/dl)(dl/dq) r - T dr/dq = k r^2 - T dr/dq.
  return moment_arm_m * moment_arm_m * stiffness_N_per_m - moment_arm_derivative_m_per_rad * tension_N;
}

double numerical_path_contribution_Nm_per_rad(const PathsAroundCoordinate& around, int path, double tension_below_N,
                                              double tension_above_N) {
  const double tau_above = tension_above_N * around.above[path].moment_arm_m;
  const double tau_below = tension_below_N * around.below[path].moment_arm_m;
  return -(tau_above - tau_below) / (2.0 * around.step);
}

}  // namespace stancesweep::stiffness
