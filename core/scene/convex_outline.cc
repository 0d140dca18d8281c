#include "core/scene/convex_outline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace sgplan::scene {
namespace {

// > 0 when o -> a -> b turns left.
double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Where the lines n_a . v = h_a and n_b . v = h_b meet (their normals are not parallel).
Eigen::Vector2d Intersection(const Eigen::Vector2d& n_a, double h_a, const Eigen::Vector2d& n_b, double h_b) {
  const double det = n_a.x() * n_b.y() - n_a.y() * n_b.x();
  return Eigen::Vector2d((h_a * n_b.y() - h_b * n_a.y()) / det, (n_a.x() * h_b - n_b.x() * h_a) / det);
}

}  // namespace

Polygon2d ConvexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  Polygon2d hull(2 * points.size());
  size_t k = 0;
  for (const Eigen::Vector2d& p : points) {  // lower chain
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);  // the last point is the first again
  return hull;
}

Polygon2d BoundedOutline(const Polygon2d& hull, size_t max_points) {
  max_points = std::max<size_t>(max_points, 3);
  if (hull.size() <= max_points) return hull;
  std::vector<Eigen::Vector2d> normals(max_points);
  std::vector<double> support(max_points);
  for (size_t k = 0; k < max_points; ++k) {
    const double angle = 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(max_points);
    normals[k] = Eigen::Vector2d(std::cos(angle), std::sin(angle));
    support[k] = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& p : hull) support[k] = std::max(support[k], normals[k].dot(p));
  }
  Polygon2d outline;
  for (size_t k = 0; k < max_points; ++k) {
    const size_t next = (k + 1) % max_points;
    const Eigen::Vector2d v = Intersection(normals[k], support[k], normals[next], support[next]);
    // A line that touches the hull only at a vertex gives the same vertex twice.
    if (outline.empty() || (v - outline.back()).norm() > 1e-9) outline.push_back(v);
  }
  if (outline.size() > 1 && (outline.front() - outline.back()).norm() <= 1e-9) outline.pop_back();
  return outline;
}

bool ConvexPolygonContains(const Polygon2d& polygon, const Eigen::Vector2d& p, double tolerance) {
  if (polygon.empty()) return false;
  if (polygon.size() == 1) return (polygon[0] - p).norm() <= tolerance;
  if (polygon.size() == 2) return DistanceToSegment(p, polygon[0], polygon[1]) <= tolerance;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    const double length = (b - a).norm();
    if (length > 0 && Cross(a, b, p) / length < -tolerance) return false;
  }
  return true;
}

}  // namespace sgplan::scene
