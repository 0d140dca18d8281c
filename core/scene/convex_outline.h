// Convex outlines of point sets in the plane, for drawing rooms: the convex hull, a polygon of a bounded number of
// sides that still contains every point, and a containment test. Pure functions, no state.
#ifndef SGPLAN_CORE_SCENE_CONVEX_OUTLINE_H_
#define SGPLAN_CORE_SCENE_CONVEX_OUTLINE_H_

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace sgplan::scene {

using Polygon2d = std::vector<Eigen::Vector2d>;

// The convex hull of `points`, counter-clockwise, without collinear vertices (Andrew's monotone chain). One point
// for a single distinct point, two for collinear points, empty for none.
Polygon2d ConvexHull(std::vector<Eigen::Vector2d> points);

// A convex polygon with at most `max_points` vertices (>= 3) that contains `hull` (a ConvexHull answer): the hull
// itself when it is small enough, else the intersection of the hull's supporting half-planes in `max_points`
// evenly spaced directions (each of those lines touches the hull, so consecutive lines meet at the vertices).
Polygon2d BoundedOutline(const Polygon2d& hull, size_t max_points);

// Whether `p` lies in the convex counter-clockwise `polygon` widened by `tolerance` metres (inside every edge's
// half-plane moved out by it; for one or two points, within it of the point or segment).
bool ConvexPolygonContains(const Polygon2d& polygon, const Eigen::Vector2d& p, double tolerance);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_CONVEX_OUTLINE_H_
