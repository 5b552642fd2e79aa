#include "core/simulate/base_of_support.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stancesweep::simulate {

namespace {
double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

double distance_to_segment(const Point2& a, const Point2& b, const Point2& p) {
  const double dx = b[0] - a[0], dz = b[1] - a[1];
  const double length2 = dx * dx + dz * dz;
  double t = length2 > 0.0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dz) / length2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dz));
}
}  // namespace

std::vector<Point2> convex_hull(std::vector<Point2> points) {
  // Andrew's monotone chain.
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Point2> hull(2 * points.size());
  std::size_t k = 0;
  for (const Point2& p : points) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

double signed_distance_to_hull(const std::vector<Point2>& hull, const Point2& p) {
  const std::size_t n = hull.size();
  if (n == 0) return -std::numeric_limits<double>::infinity();
  if (n == 1) return -std::hypot(p[0] - hull[0][0], p[1] - hull[0][1]);
  double nearest = std::numeric_limits<double>::infinity();
  bool inside = n >= 3;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = hull[i];
    const Point2& b = hull[(i + 1) % n];
    nearest = std::min(nearest, distance_to_segment(a, b, p));
    if (cross(a, b, p) < 0.0) inside = false;  // right of a counter-clockwise edge
  }
  return inside ? nearest : -nearest;
}

Point2 hull_centroid(const std::vector<Point2>& hull) {
  double area2 = 0.0, cx = 0.0, cz = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Point2& a = hull[i];
    const Point2& b = hull[(i + 1) % hull.size()];
    const double w = a[0] * b[1] - b[0] * a[1];
    area2 += w;
    cx += (a[0] + b[0]) * w;
    cz += (a[1] + b[1]) * w;
  }
  if (std::abs(area2) < 1e-300) {
    Point2 mean{0.0, 0.0};
    for (const Point2& q : hull) mean = {mean[0] + q[0] / double(hull.size()), mean[1] + q[1] / double(hull.size())};
    return mean;
  }
  return {cx / (3.0 * area2), cz / (3.0 * area2)};
}

}  // namespace stancesweep::simulate
