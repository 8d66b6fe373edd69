#include "dart/balance/support_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dart/core/error.h"

namespace dart::balance {
namespace {

double Cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

Point2 NearestOnSegment(const Point2& a, const Point2& b, const Point2& p) {
  const Point2 d = b - a;
  const double len2 = d.squaredNorm();
  if (len2 == 0) return a;
  const double t = std::clamp((p - a).dot(d) / len2, 0.0, 1.0);
  return a + t * d;
}

void CheckPolygon(const Polygon& polygon, const char* what) {
  if (polygon.empty()) Fail("{}: the polygon is empty", what);
  for (const Point2& v : polygon) {
    if (!v.allFinite()) Fail("{}: a polygon vertex is not finite", what);
  }
}

Point2 Centroid(const Polygon& polygon) {
  Point2 sum = Point2::Zero();
  for (const Point2& v : polygon) sum += v;
  return sum / static_cast<double>(polygon.size());
}

// Distance from p to the boundary (unsigned).
double BoundaryDistance(const Polygon& polygon, const Point2& p, Point2* nearest) {
  double best = std::numeric_limits<double>::infinity();
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Point2 q = NearestOnSegment(polygon[i], polygon[(i + 1) % n], p);
    const double d = (q - p).norm();
    if (d < best) {
      best = d;
      if (nearest != nullptr) *nearest = q;
    }
  }
  return best;
}

}  // namespace

Polygon ConvexHull(const std::vector<Point2>& points) {
  for (const Point2& p : points) {
    if (!p.allFinite()) Fail("convex hull: a point is not finite");
  }
  std::vector<Point2> pts = points;
  std::sort(pts.begin(), pts.end(), [](const Point2& a, const Point2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() <= 2) return pts;
  Polygon hull(2 * pts.size());
  size_t k = 0;
  for (const Point2& p : pts) {  // lower hull
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {  // upper hull
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

bool Contains(const Polygon& polygon, const Point2& p, double tolerance) {
  CheckPolygon(polygon, "point in polygon");
  return SignedDistance(polygon, p) <= tolerance;
}

double SignedDistance(const Polygon& polygon, const Point2& p) {
  CheckPolygon(polygon, "signed distance");
  if (polygon.size() == 1) return (polygon[0] - p).norm();
  const double d = BoundaryDistance(polygon, p, nullptr);
  if (polygon.size() == 2) return d;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    if (Cross(polygon[i], polygon[(i + 1) % n], p) < 0) return d;  // right of an edge: outside
  }
  return -d;
}

Polygon Shrink(const Polygon& polygon, double margin) {
  CheckPolygon(polygon, "shrink polygon");
  if (!(std::isfinite(margin) && margin >= 0))
    Fail("shrink polygon: margin must be >= 0, got {}", margin);
  if (margin == 0) return polygon;
  if (polygon.size() < 3) return {Centroid(polygon)};
  // Clip the polygon by each edge's half-plane moved inwards (Sutherland-Hodgman); exact for
  // a convex polygon.
  Polygon current = polygon;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n && !current.empty(); ++i) {
    const Point2 a = polygon[i];
    const Point2 edge = polygon[(i + 1) % n] - a;
    const Point2 normal = Point2(-edge.y(), edge.x()).normalized();  // inward for CCW
    auto side = [&](const Point2& v) { return (v - a).dot(normal) - margin; };
    Polygon next;
    for (size_t j = 0; j < current.size(); ++j) {
      const Point2& s = current[j];
      const Point2& e = current[(j + 1) % current.size()];
      const double ds = side(s);
      const double de = side(e);
      if (ds >= 0) next.push_back(s);
      if ((ds >= 0) != (de >= 0)) next.push_back(s + (ds / (ds - de)) * (e - s));
    }
    current = std::move(next);
  }
  if (current.size() < 3) return {Centroid(polygon)};
  Polygon hull = ConvexHull(current);
  if (hull.size() < 3) return {Centroid(polygon)};
  return hull;
}

Point2 Project(const Polygon& polygon, const Point2& p, double margin) {
  CheckPolygon(polygon, "project into polygon");
  if (!p.allFinite()) Fail("project into polygon: the point is not finite");
  const Polygon target = Shrink(polygon, margin);
  if (target.size() == 1) return target[0];
  if (target.size() >= 3 && SignedDistance(target, p) <= 0) return p;
  Point2 nearest = p;
  BoundaryDistance(target, p, &nearest);
  return nearest;
}

}  // namespace dart::balance
