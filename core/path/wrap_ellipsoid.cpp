#include "core/path/wrap_ellipsoid.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/input_error.h"
#include "core/path/wrap_geometry.h"

namespace stancesweep::path {

using SimTK::Vec3;
using namespace wrap_geometry;

namespace {

// OpenSim's WrapEllipsoid constants.
constexpr double kInsideTolerance = 1e-4;     // on the scaled implicit function x^T A x - 1
constexpr double kCollinearTolerance = 1e-4;  // 1 - cos of the angle p1-centre-p2
constexpr double kMuBlendMin = 0.7073;        // below: all fan (must exceed cos 45 deg)
constexpr double kMuBlendMax = 0.9;           // above: all axial
constexpr int kFanSamples = 300;
constexpr double kSvBoundaryBlend = 0.3;
constexpr double kTangentTolerance = 1e-8;    // squared residual of the tangent-point problem
constexpr int kTangentIterations = 50;
constexpr int kDampingTrials = 1000;
constexpr double kSurfaceChord_m = 0.001;     // OpenSim's desired length of a chord on the surface
constexpr int kMaxSurfaceChords = 499;
// SimmMacros' ROUNDOFF_ERROR: a coordinate this close to zero lies on a coordinate plane.
constexpr double kOnPlane = 2e-13;
constexpr int kClosestPointIterations = 64;
constexpr double kClosestPointTolerance = 1e-9;

// Nearest point of the ellipse (x/a)^2 + (y/b)^2 = 1 to (u, v): Eberly's
// Newton iteration (Graphics Gems IV) with OpenSim's treatment of the axes.
std::pair<double, double> closest_on_ellipse(double a, double b, double u, double v) {
  double a2 = a * a, b2 = b * b;
  double a2u2 = a2 * u * u, b2v2 = b2 * v * v;
  bool on_y_axis = std::abs(u) <= kOnPlane, on_x_axis = std::abs(v) <= kOnPlane;
  if (on_y_axis && on_x_axis) return a < b ? std::pair{u < 0.0 ? -a : a, v} : std::pair{u, v < 0.0 ? -b : b};
  if (on_y_axis) {
    if (a >= b || std::abs(v) >= b - a2 / b) return {u, v >= 0.0 ? b : -b};
    double y = b2 * v / (b2 - a2), y_b = y / b;
    return {a * std::sqrt(std::abs(1.0 - y_b * y_b)), y};
  }
  if (on_x_axis) {
    if (b >= a || std::abs(u) >= a - b2 / a) return {u >= 0.0 ? a : -a, v};
    double x = a2 * u / (a2 - b2), x_a = x / a;
    return {x, b * std::sqrt(std::abs(1.0 - x_a * x_a))};
  }
  double t = (u / a) * (u / a) + (v / b) * (v / b) < 1.0 ? 0.0 : std::max(a, b) * std::sqrt(u * u + v * v);
  double P = 0.0, Q = 0.0;
  for (int i = 0; i < kClosestPointIterations; ++i) {
    P = t + a2;
    Q = t + b2;
    double P2 = P * P, Q2 = Q * Q;
    double f = P2 * Q2 - a2u2 * Q2 - b2v2 * P2;
    if (std::abs(f) < kClosestPointTolerance) break;
    t -= f / (2.0 * (P * Q * (P + Q) - a2u2 * Q - b2v2 * P));
  }
  return {a2 * u / P, b2 * v / Q};
}

// Nearest point of the ellipsoid with semi-axes `a` to `p`. A point on a
// coordinate plane (or the plane `plane_axis` when given) reduces to the
// ellipse in that plane, the thinnest one when it lies on several.
Vec3 closest_on_ellipsoid(const Vec3& a, const Vec3& p, int plane_axis = -1) {
  if (plane_axis < 0) {
    double thinnest = SimTK::Infinity;
    for (int i = 0; i < 3; ++i) {
      double radii = 0.0;
      for (int j = 0; j < 3; ++j)
        if (j != i) radii += a[j];
      if (std::abs(p[i]) <= kOnPlane && thinnest > radii) {
        plane_axis = i;
        thinnest = radii;
      }
    }
  }
  if (plane_axis == 0) {
    auto [y, z] = closest_on_ellipse(a[1], a[2], p[1], p[2]);
    return {p[0], y, z};
  }
  if (plane_axis == 1) {
    auto [z, x] = closest_on_ellipse(a[2], a[0], p[2], p[0]);
    return {x, p[1], z};
  }
  if (plane_axis == 2) {
    auto [x, y] = closest_on_ellipse(a[0], a[1], p[0], p[1]);
    return {x, y, p[2]};
  }
  Vec3 a2(a[0] * a[0], a[1] * a[1], a[2] * a[2]);
  Vec3 a2p2(a2[0] * p[0] * p[0], a2[1] * p[1] * p[1], a2[2] * p[2] * p[2]);
  double inside = SimTK::square(p[0] / a[0]) + SimTK::square(p[1] / a[1]) + SimTK::square(p[2] / a[2]);
  double t = inside < 1.0 ? 0.0 : std::max({a[0], a[1], a[2]}) * p.norm();
  Vec3 PQR;
  // OpenSim leaves its output untouched when Newton fails to converge (its
  // caller then reads an earlier point); we take the last iterate instead.
  for (int i = 0; i < kClosestPointIterations; ++i) {
    PQR = a2 + Vec3(t);
    double P = PQR[0], Q = PQR[1], R = PQR[2];
    double P2 = P * P, Q2 = Q * Q, R2 = R * R;
    double f = P2 * Q2 * R2 - a2p2[0] * Q2 * R2 - a2p2[1] * P2 * R2 - a2p2[2] * P2 * Q2;
    if (std::abs(f) < kClosestPointTolerance) break;
    double PQ = P * Q, PR = P * R, QR = Q * R;
    double fp = 2.0 * (PQ * R * (QR + PR + PQ) - a2p2[0] * QR * (Q + R) - a2p2[1] * PR * (P + R) - a2p2[2] * PQ * (P + Q));
    t -= f / fp;
  }
  return {a2[0] * p[0] / PQR[0], a2[1] * p[1] / PQR[1], a2[2] * p[2] / PQR[2]};
}

// The point c1 on the surface that, with p1 and p2, fixes the wrapping plane; sv
// is the point on the chord it belongs to. fan_weight is how much of c1 came
// from the fan (-infinity when the fan was not used), which OpenSim uses when it
// mirrors c1 onto the active half.
struct PlanePoint {
  Vec3 c1{SimTK::NaN}, sv{SimTK::NaN};
  double fan_weight = -SimTK::Infinity;
  double axial_t = SimTK::NaN;  // where the chord crosses the chosen coordinate plane, as a fraction
};

// Frans technique damped near the chord's ends, where its c1 would flip side.
double damped_mu(double mu, double t) {
  double s = 1.0;
  if (t < 0.0 || t > 1.0)
    s = 0.0;
  else if (t < kSvBoundaryBlend)
    s = t / kSvBoundaryBlend;
  else if (t > 1.0 - kSvBoundaryBlend)
    s = (1.0 - t) / kSvBoundaryBlend;
  return s < 1.0 ? kMuBlendMin + s * (mu - kMuBlendMin) : mu;
}

// The fan: average direction from chord points to their nearest surface points.
Vec3 fan_direction(const Vec3& a, const Vec3& r1, const Vec3& chord) {
  Vec3 sum(0);
  for (int i = 1; i < kFanSamples - 1; ++i) {
    Vec3 sample = r1 + (double(i) / kFanSamples) * chord;
    sum += unit_or_zero(closest_on_ellipsoid(a, sample) - sample);
  }
  return unit_or_zero(sum);
}

PlanePoint plane_point(const Vec3& a, const Vec3& r1, const Vec3& r2, const Vec3& p2_to_p1,
                       EllipsoidMethod method) {
  PlanePoint out;
  Vec3 chord = r2 - r1;
  if (method == EllipsoidMethod::Midpoint) {
    out.sv = r1 + 0.5 * chord;
    out.c1 = closest_on_ellipsoid(a, out.sv);
    return out;
  }
  Vec3 direction = unit_or_zero(p2_to_p1);
  Vec3 mu(std::abs(direction[0]), std::abs(direction[1]), std::abs(direction[2]));
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (mu[i] > mu[best]) best = i;
  out.axial_t = -r1[best] / chord[best];
  Vec3 axial_sv = r1 + out.axial_t * chord;
  double mu_best = mu[best];
  if (method == EllipsoidMethod::Hybrid && mu_best > kMuBlendMin) mu_best = damped_mu(mu_best, out.axial_t);
  if (method == EllipsoidMethod::Axial || mu_best > kMuBlendMin) {
    out.c1 = closest_on_ellipsoid(a, axial_sv, best);
    out.sv = axial_sv;
  }
  if (method == EllipsoidMethod::Hybrid && mu_best < kMuBlendMax) {
    Vec3 middle = r1 + 0.5 * chord;
    Vec3 fan_c1 = closest_on_ellipsoid(a, middle + fan_direction(a, r1, chord));
    if (mu_best <= kMuBlendMin) {
      out.c1 = fan_c1;
      out.sv = middle;
      out.fan_weight = 1.0;
    } else {
      double axial_share = (mu_best - kMuBlendMin) / (kMuBlendMax - kMuBlendMin);
      out.c1 = closest_on_ellipsoid(a, axial_share * out.c1 + (1.0 - axial_share) * fan_c1);
      out.sv = axial_share * out.sv + (1.0 - axial_share) * middle;
      out.fan_weight = 1.0 - axial_share;
    }
  }
  return out;
}

// Mirrors c1 onto the active half when it lies on the other one, pulled back
// toward the dividing plane by the fan's share. Returns the mirrored point,
// before that pull, which OpenSim uses to start the tangent-point search.
Vec3 mirror_onto_active_half(PlanePoint& plane, const Vec3& a, const WrapQuadrant& q) {
  Vec3 original = plane.c1;
  plane.c1[q.axis] = -plane.c1[q.axis];
  Vec3 start = plane.c1;
  // OpenSim's test for an unset fan weight compares -inf with -inf within
  // roundoff, which is false, so an unset weight stays -inf and does not pull.
  double weight = std::min(plane.fan_weight, 1.0);
  if (weight > 0.0) {
    double bisection = 0.5 * (original[q.axis] + plane.c1[q.axis]);
    plane.c1[q.axis] += weight * (bisection - plane.c1[q.axis]);
    plane.c1 = closest_on_ellipsoid(a, plane.c1);
  }
  return start;
}

// Residuals of the tangent-point problem for r (with plane offset d of the
// tangent plane at r): r in the wrapping plane, on the ellipsoid, and p in the
// ellipsoid's tangent plane at r.
struct Residuals {
  double e[4];
  double squared = 0.0;
};

Residuals tangent_residuals(const Vec3& r, double d, const Vec3& p, const Vec3& a, const Vec3& plane_normal,
                            double plane_offset) {
  Vec3 gradient, scaled;
  for (int i = 0; i < 3; ++i) {
    gradient[i] = 2.0 * r[i] / SimTK::square(a[i]);
    scaled[i] = r[i] / a[i];
  }
  Residuals res{{SimTK::dot(plane_normal, r) + plane_offset, scaled.normSqr() - 1.0, SimTK::dot(gradient, r) + d,
                 SimTK::dot(gradient, p) + d}};
  res.squared = SimTK::square(res.e[0]) + SimTK::square(res.e[1]) + SimTK::square(res.e[2]) + SimTK::square(res.e[3]);
  return res;
}

// OpenSim's calcTangentPoint: Levenberg-Marquardt on the unknowns (r, d) from
// `start`, a step of 1/16 of the damped Gauss-Newton step grown by doubling
// while it keeps reducing the residual.
Vec3 tangent_point(double p_implicit, const Vec3& start, const Vec3& p, const Vec3& a, const Vec3& plane_normal,
                   double plane_offset) {
  if (std::abs(p_implicit) < kInsideTolerance) return p;
  Vec3 r = start;
  double d = 0.0;
  for (int i = 0; i < 3; ++i) d -= 2.0 * r[i] / SimTK::square(a[i]) * r[i];
  Residuals res = tangent_residuals(r, d, p, a, plane_normal, plane_offset);
  double ssq = res.squared, ssq_old = ssq;
  double damping = 0.01;
  auto advance = [&](const SimTK::Vec4& step, double scale) {
    for (int i = 0; i < 3; ++i) r[i] += step[i] * scale;
    d += step[3] * scale;
    res = tangent_residuals(r, d, p, a, plane_normal, plane_offset);
  };
  for (int iteration = 0; ssq > kTangentTolerance && iteration < kTangentIterations; ++iteration) {
    // Jacobian transposed: row = unknown (r_x, r_y, r_z, d), column = residual.
    SimTK::Mat44 jt;
    for (int i = 0; i < 3; ++i) {
      double a2 = SimTK::square(a[i]);
      jt(i, 0) = plane_normal[i];
      jt(i, 1) = 2.0 * r[i] / a2;
      jt(i, 2) = 2.0 * (2.0 * r[i]) / a2;
      jt(i, 3) = 2.0 * p[i] / a2;
    }
    jt(3, 0) = jt(3, 1) = 0.0;
    jt(3, 2) = jt(3, 3) = 1.0;
    // Slow down when p is nearly straight above r (OpenSim's dd factor).
    double cosine = SimTK::dot(unit_or_zero(p - r), unit_or_zero(p));
    double slow = cosine > 0.1 ? 1.0 - std::pow(cosine, 100) : 1.0;
    SimTK::Vec4 descent = -(jt * SimTK::Vec4(res.e[0], res.e[1], res.e[2], res.e[3]));
    SimTK::Mat44 normal = jt * ~jt;
    SimTK::Vec4 diagonal(normal(0, 0), normal(1, 1), normal(2, 2), normal(3, 3));
    SimTK::Vec4 step(0);
    for (int trial = 0; ssq >= ssq_old && trial < kDampingTrials; ++trial) {
      for (int i = 0; i < 4; ++i) normal(i, i) = diagonal[i] * (1.0 + damping);
      SimTK::Mat44 inverse = normal.invert();
      for (int i = 0; i < 4; ++i) {
        step[i] = 0.0;
        for (int j = 0; j < 4; ++j) step[i] += slow * inverse(i, j) * descent[j] / 16.0;
      }
      advance(step, 1.0);
      ssq_old = ssq;
      ssq = res.squared;
      damping *= 4.0;
    }
    damping /= 8.0;
    double scale = 0.5;
    for (int trial = 0; ssq <= ssq_old && trial < kDampingTrials; ++trial) {
      scale *= 2.0;
      advance(step, scale);
      ssq_old = ssq;
      ssq = res.squared;
    }
    advance(step, -scale);
    ssq = ssq_old = res.squared;
  }
  return r;
}

// OpenSim's CalcDistanceOnEllipsoid: the wrapping plane's cut through the
// surface from r1 to r2, as a polyline of about 1 mm chords (all in scaled units).
struct SurfacePolyline {
  std::vector<Vec3> points;
  double length = 0.0;
};

SurfacePolyline surface_polyline(const Vec3& r1, const Vec3& r2, const Vec3& a, const Vec3& plane_normal,
                                 double plane_offset, bool far_side, double factor) {
  SurfacePolyline out;
  double chord_m = (r1 - r2).norm() / factor;
  if (!(chord_m >= kSurfaceChord_m)) {
    out.points = {r1, r2};
    out.length = chord_m * factor;
    return out;
  }
  int chords = std::min(kMaxSurfaceChords, int(chord_m / kSurfaceChord_m));
  // Centre of the fan of rays: where the plane meets the axis it is most perpendicular to.
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(plane_normal[i]) > std::abs(plane_normal[axis])) axis = i;
  Vec3 centre(0);
  centre[axis] = -plane_offset / plane_normal[axis];
  Vec3 ray1 = unit_or_zero(r1 - centre), ray2 = unit_or_zero(r2 - centre);
  double angle = std::acos(SimTK::dot(ray1, ray2));
  double step = far_side ? -(2.0 * SimTK::Pi - angle) / chords : angle / chords;
  Vec3 normal = unit_or_zero(SimTK::cross(ray1, ray2));
  Vec3 across = SimTK::cross(normal, ray1);
  out.points.push_back(r1);
  for (int i = 1; i < chords; ++i) {
    double phi = i * step;
    Vec3 ray = std::cos(phi) * ray1 + std::sin(phi) * across;
    // Where the ray from the centre leaves the ellipsoid.
    Vec3 f1, f2;
    for (int k = 0; k < 3; ++k) {
      f1[k] = ray[k] / a[k];
      f2[k] = centre[k] / a[k];
    }
    double qa = f1.normSqr(), qb = 2.0 * SimTK::dot(f1, f2), qc = f2.normSqr() - 1.0;
    out.points.push_back(centre + (-qb + std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa) * ray);
  }
  out.points.push_back(r2);
  for (std::size_t i = 0; i + 1 < out.points.size(); ++i) out.length += (out.points[i + 1] - out.points[i]).norm();
  return out;
}

// OpenSim's test for a constrained wrap that leaves r1 or r2 heading back toward its end point.
bool wraps_the_wrong_way(const SurfacePolyline& path, const Vec3& p1, const Vec3& p2, const Vec3& r1,
                         const Vec3& r2) {
  const Vec3& w1 = path.points[1];
  const Vec3& w2 = path.points[path.points.size() - 2];
  return SimTK::dot(unit_or_zero(p1 - r1), unit_or_zero(w1 - r1)) > 0.0 ||
         SimTK::dot(unit_or_zero(p2 - r2), unit_or_zero(w2 - r2)) > 0.0;
}

double implicit(const Vec3& p, const Vec3& a) {
  return SimTK::square(p[0] / a[0]) + SimTK::square(p[1] / a[1]) + SimTK::square(p[2] / a[2]) - 1.0;
}

}  // namespace

EllipsoidMethod parse_ellipsoid_method(const model::PathWrap& wrap) {
  if (wrap.method == "hybrid") return EllipsoidMethod::Hybrid;
  if (wrap.method == "midpoint") return EllipsoidMethod::Midpoint;
  if (wrap.method == "axial") return EllipsoidMethod::Axial;
  throw InputError({wrap.where.file, wrap.where.line, "method"},
                   "unknown wrap method \"" + wrap.method + "\"; expected hybrid, midpoint or axial");
}

LineWrap wrap_line_ellipsoid(const WrapEllipsoid& ellipsoid, EllipsoidMethod method, const Vec3& p1_W,
                             const Vec3& p2_W) {
  LineWrap out;
  // OpenSim scales every coordinate so that the semi-axes average 1.
  const double factor = 3.0 / ellipsoid.semi_axes_m.sum();
  const Vec3 p1 = p1_W * factor, p2 = p2_W * factor, a = ellipsoid.semi_axes_m * factor;
  const WrapQuadrant& q = ellipsoid.quadrant;
  double p1_implicit = implicit(p1, a), p2_implicit = implicit(p2, a);
  if (p1_implicit < -kInsideTolerance || p2_implicit < -kInsideTolerance) {
    out.status = WrapStatus::InsideRadius;
    return out;
  }
  const Vec3 p1p2 = p1 - p2;
  if (std::abs(SimTK::dot(unit_or_zero(p1), unit_or_zero(p2)) - 1.0) < kCollinearTolerance) return out;

  // Where the segment's line crosses the surface: p2 + l (p1 - p2).
  Vec3 f1, f2;
  for (int i = 0; i < 3; ++i) {
    f1[i] = p1p2[i] / a[i];
    f2[i] = p2[i] / a[i];
  }
  double qa = f1.normSqr(), qb = 2.0 * SimTK::dot(f1, f2), qc = f2.normSqr() - 1.0;
  double discriminant = qb * qb - 4.0 * qa * qc;
  if (discriminant < 0.0) return out;
  double l1 = (-qb + std::sqrt(discriminant)) / (2.0 * qa), l2 = (-qb - std::sqrt(discriminant)) / (2.0 * qa);
  if (!(0.0 < l1 && l1 < 1.0) || !(0.0 < l2 && l2 < 1.0)) return out;
  Vec3 entry = p2 + l1 * p1p2, exit = p2 + l2 * p1p2;

  PlanePoint plane = plane_point(a, entry, exit, p1p2, method);
  // OpenSim starts the tangent search from c1, so the path stays on c1's side;
  // the axial method keeps the crossing points when the chord misses its plane.
  bool start_from_c1 = method != EllipsoidMethod::Axial || (plane.axial_t > 0.0 && plane.axial_t < 1.0);
  Vec3 start1 = start_from_c1 ? plane.c1 : entry, start2 = start_from_c1 ? plane.c1 : exit;
  if (q.constrained() && sign_of(plane.c1[q.axis]) != q.sign) start1 = start2 = mirror_onto_active_half(plane, a, q);

  Vec3 plane_normal = unit_or_zero(SimTK::cross(p1p2, p1 - plane.c1));
  double plane_offset = -SimTK::dot(plane_normal, plane.c1);
  Vec3 r1 = tangent_point(p1_implicit, start1, p1, a, plane_normal, plane_offset);
  Vec3 r2 = tangent_point(p2_implicit, start2, p2, a, plane_normal, plane_offset);

  SurfacePolyline path = surface_polyline(r1, r2, a, plane_normal, plane_offset, false, factor);
  if (q.constrained() && path.points.size() > 2 && wraps_the_wrong_way(path, p1, p2, r1, r2))
    path = surface_polyline(r1, r2, a, plane_normal, plane_offset, true, factor);

  out.status = WrapStatus::MandatoryWrap;
  out.r1_W = r1 / factor;
  out.r2_W = r2 / factor;
  out.arc_length_m = path.length / factor;
  return out;
}

}  // namespace stancesweep::path
