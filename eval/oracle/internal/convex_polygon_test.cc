#include "eval/oracle/internal/convex_polygon.h"

#include <cmath>
#include <optional>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::eval::oracle::internal {
namespace {

double Area(const ConvexPolygon& polygon) {
  const std::vector<Vec2>& v = polygon.vertices();
  double twice = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % v.size()];
    twice += a.x * b.y - a.y * b.x;
  }
  return twice / 2.0;  // positive for counter-clockwise
}

TEST(ConvexPolygonTest, HullDropsInteriorRepeatedAndCollinearPoints) {
  const ConvexPolygon square = ConvexPolygon::Hull(
      {{1, 1}, {0, 0}, {0.5, 0.5}, {1, 0}, {0, 1}, {0, 0}, {0.5, 0}, {0, 1 + 1e-15}});
  ASSERT_EQ(square.vertices().size(), 4u);
  EXPECT_DOUBLE_EQ(Area(square), 1.0);  // counter-clockwise
}

TEST(ConvexPolygonTest, HullOfCollinearPointsIsASegmentAndOfOnePointAPoint) {
  const ConvexPolygon segment = ConvexPolygon::Hull({{0, 0}, {2, 1}, {1, 0.5}, {-2, -1}});
  ASSERT_EQ(segment.vertices().size(), 2u);
  EXPECT_DOUBLE_EQ(segment.XRange().lo, -2.0);
  EXPECT_DOUBLE_EQ(segment.XRange().hi, 2.0);
  EXPECT_EQ(ConvexPolygon::Hull({{0.3, 0.4}, {0.3, 0.4}}).vertices().size(), 1u);
  EXPECT_TRUE(ConvexPolygon::Hull({}).empty());
}

TEST(ConvexPolygonTest, ClipKeepsThePartInsideTheHalfPlane) {
  const ConvexPolygon square = ConvexPolygon::Box(0, 1, 0, 1);
  const ConvexPolygon left = square.Clip({{1, 0}, 0.25});
  EXPECT_NEAR(Area(left), 0.25, 1e-15);
  EXPECT_NEAR(left.XRange().hi, 0.25, 1e-15);
  // the diagonal x + y <= 1 halves it
  const double r = 1 / std::sqrt(2.0);
  EXPECT_NEAR(Area(square.Clip({{r, r}, r})), 0.5, 1e-15);
  EXPECT_TRUE(square.Clip({{1, 0}, -0.5}).empty());
  EXPECT_EQ(square.Clip({{1, 0}, 2.0}).vertices().size(), 4u);
}

TEST(ConvexPolygonTest, ClipOfDegeneratePolygonsIsExact) {
  const ConvexPolygon segment = ConvexPolygon::Hull({{0, 0}, {1, 0}});
  const ConvexPolygon half = segment.Clip({{1, 0}, 0.5});
  ASSERT_EQ(half.vertices().size(), 2u);
  EXPECT_DOUBLE_EQ(half.XRange().hi, 0.5);
  const ConvexPolygon point = ConvexPolygon::Hull({{0.2, 0.2}});
  EXPECT_EQ(point.Clip({{0, 1}, 0.2}).vertices().size(), 1u);  // on the boundary: kept
  EXPECT_TRUE(point.Clip({{0, 1}, 0.1}).empty());
  // a zero normal (PullBack of a singular map) keeps everything or nothing
  EXPECT_FALSE(point.Clip({{0, 0}, 0.0}).empty());
  EXPECT_TRUE(point.Clip({{0, 0}, -1.0}).empty());
}

TEST(ConvexPolygonTest, SingularMapGivesASegmentAndSweepThickensIt) {
  const ConvexPolygon square = ConvexPolygon::Box(-1, 1, -1, 1);
  const ConvexPolygon line = square.Map({1.0, 0.1, 0.0, 0.0});  // (x + 0.1 y, 0)
  ASSERT_EQ(line.vertices().size(), 2u);
  EXPECT_NEAR(line.XRange().lo, -1.1, 1e-15);
  EXPECT_NEAR(line.XRange().hi, 1.1, 1e-15);
  const ConvexPolygon band = line.SweepVertically(0.5);
  EXPECT_NEAR(Area(band), 2.2, 1e-14);
  const ConvexPolygon point_swept = ConvexPolygon::Hull({{0, 0}}).SweepVertically(0.5);
  ASSERT_EQ(point_swept.vertices().size(), 2u);
}

TEST(ConvexPolygonTest, MapWithNegativeDeterminantStaysCounterClockwise) {
  const ConvexPolygon flipped = ConvexPolygon::Box(0, 1, 0, 2).Map({1.0, 0.0, 0.0, -1.0});
  EXPECT_NEAR(Area(flipped), 2.0, 1e-15);
}

TEST(ConvexPolygonTest, IntersectsDetectsOverlapTouchingAndSeparation) {
  const ConvexPolygon a = ConvexPolygon::Box(0, 1, 0, 1);
  EXPECT_TRUE(a.Intersects(ConvexPolygon::Box(0.5, 2, 0.5, 2)));
  EXPECT_TRUE(a.Intersects(ConvexPolygon::Box(1, 2, 0, 1)));  // a shared edge
  EXPECT_FALSE(a.Intersects(ConvexPolygon::Box(1.001, 2, 0, 1)));
  // a segment crossing the square without a vertex inside it
  EXPECT_TRUE(a.Intersects(ConvexPolygon::Hull({{-1, 0.5}, {2, 0.5}})));
  EXPECT_FALSE(a.Intersects(ConvexPolygon::Hull({{-1, 1.5}, {2, 1.5}})));
  // a point
  EXPECT_TRUE(ConvexPolygon::Hull({{0.5, 0.5}}).Intersects(a));
  EXPECT_FALSE(ConvexPolygon::Hull({{1.5, 0.5}}).Intersects(a));
  EXPECT_FALSE(a.Intersects(ConvexPolygon()));
}

TEST(ConvexPolygonTest, VerticalSliceOfATriangle) {
  const ConvexPolygon triangle = ConvexPolygon::Hull({{0, 0}, {2, 0}, {0, 2}});
  const std::optional<Interval> slice = triangle.VerticalSlice(0.5);
  ASSERT_TRUE(slice.has_value());
  EXPECT_NEAR(slice->lo, 0.0, 1e-15);
  EXPECT_NEAR(slice->hi, 1.5, 1e-15);
  const std::optional<Interval> edge = triangle.VerticalSlice(0.0);  // the vertical edge
  ASSERT_TRUE(edge.has_value());
  EXPECT_NEAR(edge->hi - edge->lo, 2.0, 1e-15);
  EXPECT_FALSE(triangle.VerticalSlice(2.1).has_value());
  EXPECT_FALSE(triangle.VerticalSlice(-0.1).has_value());
}

TEST(ConvexPolygonTest, PullBackGivesThePreimage) {
  // (x, y) -> (x, 2 y): y' <= 1 pulls back to y <= 1/2
  const HalfPlane h = PullBack({{0, 1}, 1.0}, {1.0, 0.0, 0.0, 2.0});
  EXPECT_NEAR(h.normal.x, 0.0, 1e-15);
  EXPECT_NEAR(h.normal.y, 1.0, 1e-15);
  EXPECT_NEAR(h.offset, 0.5, 1e-15);
  // (x, y) -> (x + y, 0): x' <= 1 pulls back to x + y <= 1
  const HalfPlane diagonal = PullBack({{1, 0}, 1.0}, {1.0, 1.0, 0.0, 0.0});
  EXPECT_NEAR(diagonal.normal.x, 1 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(diagonal.offset, 1 / std::sqrt(2.0), 1e-15);
  // the same map sends y' <= -1 to the empty set
  const HalfPlane none = PullBack({{0, 1}, -1.0}, {1.0, 1.0, 0.0, 0.0});
  EXPECT_TRUE(ConvexPolygon::Box(0, 1, 0, 1).Clip(none).empty());
}

}  // namespace
}  // namespace ctxrl::eval::oracle::internal
