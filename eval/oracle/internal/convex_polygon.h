// File: eval/oracle/internal/convex_polygon.h
//
// Convex polygons in the plane, the exact reachable and viable sets of one axis of the double
// integrator (eval/oracle/double_integrator_oracle.h): the set of (position, velocity) states
// an axis can reach in t steps, or from which it can stay inside a strip, is a convex polygon,
// since the dynamics are linear and the force and velocity bounds are intervals.
//
// A polygon is kept as its vertices in counter-clockwise order. Degenerate polygons are
// allowed and stay exact: one vertex is a point, two a segment, none the empty set. Every
// operation tolerates rounding by `kTolerance` (a point that far outside a half-plane counts
// as inside), and vertices closer than that are merged, so no edge is too short to give a
// well-defined normal.
#ifndef CTXRL_EVAL_ORACLE_INTERNAL_CONVEX_POLYGON_H_
#define CTXRL_EVAL_ORACLE_INTERNAL_CONVEX_POLYGON_H_

#include <optional>
#include <utility>
#include <vector>

namespace ctxrl::eval::oracle::internal {

// Rounding slack of the set operations, in the units of the coordinates (here m and m/s,
// both within [-1, 1]).
inline constexpr double kTolerance = 1e-12;

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

// The closed half-plane {z : normal . z <= offset}; `normal` has unit length.
struct HalfPlane {
  Vec2 normal;
  double offset = 0.0;
};

// The linear map z -> [[xx, xy], [yx, yy]] z.
struct Mat2 {
  double xx = 1.0, xy = 0.0;
  double yx = 0.0, yy = 1.0;
};

// A closed interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

class ConvexPolygon {
 public:
  // The empty set.
  ConvexPolygon() = default;

  // The convex hull of `points` (any number, any order, repeats allowed).
  static ConvexPolygon Hull(std::vector<Vec2> points);
  // The axis-aligned rectangle [x_min, x_max] x [y_min, y_max]. REQUIRES: min <= max.
  static ConvexPolygon Box(double x_min, double x_max, double y_min, double y_max);

  bool empty() const { return vertices_.empty(); }
  // Counter-clockwise, no two within kTolerance of each other: [0] empty, [1] a point, [2] a
  // segment, [>= 3] a polygon with an interior.
  const std::vector<Vec2>& vertices() const { return vertices_; }

  // Half-planes whose intersection is this polygon, for degenerate ones too (a segment is its
  // line from both sides and its two end caps, a point four axis-aligned half-planes).
  // REQUIRES: !empty().
  std::vector<HalfPlane> HalfPlanes() const;

  // The part of this polygon in `half_plane` (points up to kTolerance outside count).
  ConvexPolygon Clip(const HalfPlane& half_plane) const;
  // Clip by every half-plane in turn.
  ConvexPolygon ClipAll(const std::vector<HalfPlane>& half_planes) const;
  // The image under `map` (any 2x2 matrix, singular ones included).
  ConvexPolygon Map(const Mat2& map) const;
  // The Minkowski sum with the vertical segment {(0, s) : |s| <= half_height}.
  // REQUIRES: half_height >= 0.
  ConvexPolygon SweepVertically(double half_height) const;

  // Whether the two polygons share a point (within kTolerance).
  bool Intersects(const ConvexPolygon& other) const;
  // The y-values of the polygon on the vertical line through x (within kTolerance); nullopt
  // when the line misses it.
  std::optional<Interval> VerticalSlice(double x) const;
  // The x-extent [min x, max x]. REQUIRES: !empty().
  Interval XRange() const;

 private:
  explicit ConvexPolygon(std::vector<Vec2> vertices) : vertices_(std::move(vertices)) {}

  std::vector<Vec2> vertices_;
};

// {z : (map^T normal) . z <= offset}: the points whose image under `map` lies in
// `half_plane`, normalised. For a map that sends the normal to zero, the whole plane (offset
// >= 0) or nothing: returned as {0 . z <= offset}, which Clip honours.
HalfPlane PullBack(const HalfPlane& half_plane, const Mat2& map);

}  // namespace ctxrl::eval::oracle::internal

#endif  // CTXRL_EVAL_ORACLE_INTERNAL_CONVEX_POLYGON_H_
