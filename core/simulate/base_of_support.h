#pragma once
// The base of support (method.md 6): the convex hull of the foot contact points
// projected on the platform plane, and how far a point is inside it.
#include <array>
#include <vector>

namespace stancesweep::simulate {

using Point2 = std::array<double, 2>;  // (x, z) on the horizontal platform plane, m

// Counter-clockwise hull vertices (x to the right, z up); collinear points dropped.
std::vector<Point2> convex_hull(std::vector<Point2> points);

// Distance from `p` to the hull's boundary: positive inside, negative outside,
// continuous everywhere (the fall detector's witness function). A hull of fewer
// than three vertices has no inside: the distance is minus the distance to it.
double signed_distance_to_hull(const std::vector<Point2>& hull, const Point2& p);

Point2 hull_centroid(const std::vector<Point2>& hull);  // area centroid

}  // namespace stancesweep::simulate
