#include "dart/balance/support_polygon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dart/core/error.h"

namespace dart::balance {
namespace {

Polygon Rectangle() {  // 0.2 x 0.1, as ConvexHull orders it
  return ConvexHull({{0.2, 0.1}, {0, 0}, {0.2, 0}, {0, 0.1}, {0.1, 0.05}, {0.1, 0}});
}

TEST(ConvexHull, RectangleWithInteriorAndEdgePoints) {
  const Polygon hull = Rectangle();
  ASSERT_EQ(hull.size(), 4u);  // interior (0.1, 0.05) and edge-midpoint (0.1, 0) dropped
  EXPECT_EQ(hull[0], Point2(0, 0));
  EXPECT_EQ(hull[1], Point2(0.2, 0));
  EXPECT_EQ(hull[2], Point2(0.2, 0.1));
  EXPECT_EQ(hull[3], Point2(0, 0.1));
}

TEST(ConvexHull, TriangleIsCounterClockwise) {
  const Polygon hull = ConvexHull({{1, 0}, {0, 1}, {0, 0}, {1, 0}});
  ASSERT_EQ(hull.size(), 3u);
  double area2 = 0;
  for (size_t i = 0; i < 3; ++i) {
    const Point2& a = hull[i];
    const Point2& b = hull[(i + 1) % 3];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_DOUBLE_EQ(area2, 1.0);  // positive: counter-clockwise
}

TEST(ConvexHull, CollinearAndDegenerate) {
  const Polygon line = ConvexHull({{0, 0}, {2, 2}, {1, 1}, {0.5, 0.5}});
  ASSERT_EQ(line.size(), 2u);
  EXPECT_EQ(line[0], Point2(0, 0));
  EXPECT_EQ(line[1], Point2(2, 2));
  EXPECT_EQ(ConvexHull({{1, 1}, {1, 1}}).size(), 1u);
  EXPECT_TRUE(ConvexHull({}).empty());
  EXPECT_THROW(ConvexHull({{0, std::numeric_limits<double>::quiet_NaN()}}), Error);
  // Signed distance to a segment is the plain distance.
  EXPECT_NEAR(SignedDistance(line, {1, 0}), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(SignedDistance(line, {1, 1}), 0.0, 1e-15);
  EXPECT_EQ(Project(line, {1, 0}), Point2(0.5, 0.5));
}

TEST(SupportPolygon, ContainsAndSignedDistanceOnRectangle) {
  const Polygon rect = Rectangle();
  EXPECT_TRUE(Contains(rect, {0.1, 0.05}));
  EXPECT_NEAR(SignedDistance(rect, {0.1, 0.05}), -0.05, 1e-15);
  EXPECT_NEAR(SignedDistance(rect, {0.19, 0.05}), -0.01, 1e-15);
  EXPECT_FALSE(Contains(rect, {0.3, 0.05}));
  EXPECT_NEAR(SignedDistance(rect, {0.3, 0.05}), 0.1, 1e-15);
  EXPECT_NEAR(SignedDistance(rect, {0.5, 0.5}), std::hypot(0.3, 0.4), 1e-15);  // corner region
  // Exactly on an edge and on a vertex: inside, distance zero.
  EXPECT_TRUE(Contains(rect, {0.2, 0.05}));
  EXPECT_EQ(SignedDistance(rect, {0.2, 0.05}), 0.0);
  EXPECT_TRUE(Contains(rect, {0.0, 0.0}));
  EXPECT_EQ(SignedDistance(rect, {0.0, 0.0}), 0.0);
  EXPECT_FALSE(Contains(rect, {0.2 + 1e-9, 0.05}));
  EXPECT_THROW(SignedDistance(Polygon{}, {0, 0}), Error);
}

TEST(SupportPolygon, TriangleEdgeCases) {
  const Polygon tri = ConvexHull({{0, 0}, {1, 0}, {0, 1}});
  EXPECT_TRUE(Contains(tri, {0.5, 0.5}));  // on the hypotenuse
  EXPECT_NEAR(SignedDistance(tri, {0.5, 0.5}), 0.0, 1e-15);
  EXPECT_FALSE(Contains(tri, {0.6, 0.6}));
  EXPECT_NEAR(SignedDistance(tri, {0.6, 0.6}), 0.2 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(SignedDistance(tri, {0.1, 0.1}), -0.1, 1e-15);
}

TEST(SupportPolygon, ProjectAndShrink) {
  const Polygon rect = Rectangle();
  EXPECT_EQ(Project(rect, {0.1, 0.05}), Point2(0.1, 0.05));  // inside: unchanged
  EXPECT_EQ(Project(rect, {0.3, 0.05}), Point2(0.2, 0.05));  // edge region
  EXPECT_EQ(Project(rect, {0.5, -0.5}), Point2(0.2, 0.0));   // corner region
  const Polygon shrunk = Shrink(rect, 0.02);
  ASSERT_EQ(shrunk.size(), 4u);
  for (const Point2& expected :
       {Point2(0.02, 0.02), Point2(0.18, 0.02), Point2(0.18, 0.08), Point2(0.02, 0.08)}) {
    int found = 0;
    for (const Point2& v : shrunk) found += (v - expected).norm() < 1e-12 ? 1 : 0;
    EXPECT_EQ(found, 1) << expected.transpose();
  }
  const Point2 p = Project(rect, {0.3, 0.05}, 0.02);
  EXPECT_TRUE(p.isApprox(Point2(0.18, 0.05), 1e-12));
  EXPECT_NEAR(SignedDistance(rect, p), -0.02, 1e-12);
  const Point2 corner = Project(rect, {1, 1}, 0.02);
  EXPECT_TRUE(corner.isApprox(Point2(0.18, 0.08), 1e-12));
  // A point already deeper than the margin stays.
  EXPECT_EQ(Project(rect, {0.1, 0.05}, 0.02), Point2(0.1, 0.05));
  // A margin wider than the inradius (0.05) collapses to the centre.
  const Polygon gone = Shrink(rect, 0.06);
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_TRUE(gone[0].isApprox(Point2(0.1, 0.05), 1e-12));
  EXPECT_TRUE(Project(rect, {3, 3}, 0.06).isApprox(Point2(0.1, 0.05), 1e-12));
  EXPECT_THROW(Shrink(rect, -0.1), Error);
}

}  // namespace
}  // namespace dart::balance
