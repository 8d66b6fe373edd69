// 2D support-polygon helpers: turn a reference ZMP into a feasible one. A polygon is a convex
// vertex list in counter-clockwise order without repeated or collinear vertices, as ConvexHull
// returns it; it may be degenerate: a segment (2 vertices) or a point (1 vertex).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace dart::balance {

using Point2 = Eigen::Vector2d;
using Polygon = std::vector<Point2>;

// Convex hull (Andrew's monotone chain), counter-clockwise, starting at the lowest-x (then
// lowest-y) point; collinear and duplicate points are dropped. All collinear input gives the
// two extreme points; an empty input gives an empty polygon. Throws on non-finite points.
Polygon ConvexHull(const std::vector<Point2>& points);

// True if p is inside or on the boundary (within `tolerance` metres).
bool Contains(const Polygon& polygon, const Point2& p, double tolerance = 1e-12);

// Signed distance to the boundary: negative inside, zero on an edge, positive outside. For a
// degenerate polygon (segment, point) it is the distance, never negative. Throws on empty.
double SignedDistance(const Polygon& polygon, const Point2& p);

// The polygon shrunk inwards by margin >= 0 (each edge moved in by `margin`). When the margin is
// larger than the polygon's inradius the result collapses to its vertex centroid (one vertex).
Polygon Shrink(const Polygon& polygon, double margin);

// The nearest point of the polygon (shrunk by `margin`) to p; p itself if it is inside.
Point2 Project(const Polygon& polygon, const Point2& p, double margin = 0.0);

}  // namespace dart::balance
