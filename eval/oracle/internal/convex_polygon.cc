#include "eval/oracle/internal/convex_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "base/check.h"

namespace ctxrl::eval::oracle::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

double Dot(const Vec2& a, const Vec2& b) { return a.x * b.x + a.y * b.y; }

double Distance(const Vec2& a, const Vec2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

HalfPlane Normalised(Vec2 normal, double offset) {
  const double norm = std::hypot(normal.x, normal.y);
  if (norm < 1e-300) return {{0.0, 0.0}, offset};
  return {{normal.x / norm, normal.y / norm}, offset / norm};
}

// Drops near-duplicates and vertices within kTolerance of the chord of their neighbours, so
// that every edge normal is well defined relative to the rounding of its end points (an edge
// short enough to have an imprecise normal then sits at a sharp corner, which the error
// cannot cut into). A pass never drops two neighbours, so each drop is judged against the
// vertices that stay, and moves the boundary by at most kTolerance.
std::vector<Vec2> Simplify(std::vector<Vec2> ring) {
  for (bool changed = true; changed && ring.size() >= 2;) {
    changed = false;
    const size_t n = ring.size();
    std::vector<char> dropped(n, 0);
    size_t remaining = n;
    for (size_t i = 0; i < n && remaining > 1; ++i) {
      const size_t prev = (i + n - 1) % n, next = (i + 1) % n;
      if (dropped[prev] || (i + 1 == n && dropped[0])) continue;
      const Vec2& a = ring[prev];
      const Vec2& b = ring[i];
      const Vec2& c = ring[next];
      bool drop = Distance(b, c) <= kTolerance;
      if (!drop && n >= 3) {
        const double base = Distance(a, c);
        drop = base > kTolerance && std::abs(Cross(a, c, b)) <= kTolerance * base;
      }
      if (drop) {
        dropped[i] = 1;
        --remaining;
        changed = true;
      }
    }
    if (!changed) break;
    std::vector<Vec2> kept;
    kept.reserve(remaining);
    for (size_t i = 0; i < n; ++i) {
      if (!dropped[i]) kept.push_back(ring[i]);
    }
    ring = std::move(kept);
  }
  return ring;
}

}  // namespace

ConvexPolygon ConvexPolygon::Hull(std::vector<Vec2> points) {
  if (points.empty()) return ConvexPolygon();
  std::sort(points.begin(), points.end(),
            [](const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  // Andrew's monotone chain: lower hull left to right, then upper hull right to left
  std::vector<Vec2> hull(2 * points.size());
  size_t k = 0;
  for (const Vec2& p : points) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  const size_t lower = k + 1;
  for (size_t i = points.size() - 1; i-- > 0;) {
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k > 1 ? k - 1 : k);  // the last point repeats the first
  return ConvexPolygon(Simplify(std::move(hull)));
}

ConvexPolygon ConvexPolygon::Box(double x_min, double x_max, double y_min, double y_max) {
  CTXRL_CHECK(x_min <= x_max && y_min <= y_max)
      << "Box [" << x_min << ", " << x_max << "] x [" << y_min << ", " << y_max << "]";
  return Hull({{x_min, y_min}, {x_max, y_min}, {x_max, y_max}, {x_min, y_max}});
}

std::vector<HalfPlane> ConvexPolygon::HalfPlanes() const {
  CTXRL_CHECK(!empty()) << "HalfPlanes of the empty polygon";
  const std::vector<Vec2>& v = vertices_;
  if (v.size() == 1) {
    return {
        {{1.0, 0.0}, v[0].x}, {{-1.0, 0.0}, -v[0].x}, {{0.0, 1.0}, v[0].y}, {{0.0, -1.0}, -v[0].y}};
  }
  if (v.size() == 2) {
    const Vec2 along = {v[1].x - v[0].x, v[1].y - v[0].y};
    const Vec2 across = {along.y, -along.x};
    return {Normalised(across, Dot(across, v[0])),
            Normalised({-across.x, -across.y}, -Dot(across, v[0])),
            Normalised(along, Dot(along, v[1])),
            Normalised({-along.x, -along.y}, -Dot(along, v[0]))};
  }
  std::vector<HalfPlane> planes;
  planes.reserve(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % v.size()];
    const Vec2 outward = {b.y - a.y, a.x - b.x};  // counter-clockwise: the right of a -> b
    planes.push_back(Normalised(outward, Dot(outward, a)));
  }
  return planes;
}

ConvexPolygon ConvexPolygon::Clip(const HalfPlane& half_plane) const {
  const size_t n = vertices_.size();
  if (n == 0) return ConvexPolygon();
  std::vector<double> excess(n);
  bool all_inside = true;
  for (size_t i = 0; i < n; ++i) {
    excess[i] = Dot(half_plane.normal, vertices_[i]) - half_plane.offset;
    all_inside = all_inside && excess[i] <= kTolerance;
  }
  if (all_inside) return *this;
  // Sutherland-Hodgman against one plane (for one or two vertices too: their edges are the
  // vertex to itself, or the segment both ways)
  std::vector<Vec2> out;
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    const bool inside_i = excess[i] <= kTolerance;
    const bool inside_j = excess[j] <= kTolerance;
    if (inside_i) out.push_back(vertices_[i]);
    if (inside_i != inside_j) {
      const double t = std::clamp(excess[i] / (excess[i] - excess[j]), 0.0, 1.0);
      out.push_back({vertices_[i].x + t * (vertices_[j].x - vertices_[i].x),
                     vertices_[i].y + t * (vertices_[j].y - vertices_[i].y)});
    }
  }
  // clipping keeps a proper polygon convex and counter-clockwise; degenerate ones may come
  // out in any order
  if (n <= 2 || out.size() <= 2) return Hull(std::move(out));
  return ConvexPolygon(Simplify(std::move(out)));
}

ConvexPolygon ConvexPolygon::ClipAll(const std::vector<HalfPlane>& half_planes) const {
  ConvexPolygon result = *this;
  for (const HalfPlane& plane : half_planes) {
    if (result.empty()) break;
    result = result.Clip(plane);
  }
  return result;
}

ConvexPolygon ConvexPolygon::Map(const Mat2& map) const {
  std::vector<Vec2> image;
  image.reserve(vertices_.size());
  for (const Vec2& z : vertices_) {
    image.push_back({map.xx * z.x + map.xy * z.y, map.yx * z.x + map.yy * z.y});
  }
  return Hull(std::move(image));
}

ConvexPolygon ConvexPolygon::SweepVertically(double half_height) const {
  CTXRL_CHECK(half_height >= 0.0) << "SweepVertically by " << half_height;
  std::vector<Vec2> swept;
  swept.reserve(2 * vertices_.size());
  for (const Vec2& z : vertices_) {
    swept.push_back({z.x, z.y - half_height});
    swept.push_back({z.x, z.y + half_height});
  }
  return Hull(std::move(swept));
}

bool ConvexPolygon::Intersects(const ConvexPolygon& other) const {
  if (empty() || other.empty()) return false;
  return !ClipAll(other.HalfPlanes()).empty();
}

std::optional<Interval> ConvexPolygon::VerticalSlice(double x) const {
  const size_t n = vertices_.size();
  if (n == 0) return std::nullopt;
  double lo = kInf, hi = -kInf;
  auto include = [&](double y) {
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  };
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = vertices_[i];
    const Vec2& b = vertices_[(i + 1) % n];
    if (x < std::min(a.x, b.x) - kTolerance || x > std::max(a.x, b.x) + kTolerance) continue;
    if (std::abs(b.x - a.x) <= kTolerance) {
      include(a.y);
      include(b.y);
    } else {
      const double t = std::clamp((x - a.x) / (b.x - a.x), 0.0, 1.0);
      include(a.y + t * (b.y - a.y));
    }
  }
  if (lo > hi) return std::nullopt;
  return Interval{lo, hi};
}

Interval ConvexPolygon::XRange() const {
  CTXRL_CHECK(!empty()) << "XRange of the empty polygon";
  Interval range{kInf, -kInf};
  for (const Vec2& z : vertices_) {
    range.lo = std::min(range.lo, z.x);
    range.hi = std::max(range.hi, z.x);
  }
  return range;
}

HalfPlane PullBack(const HalfPlane& half_plane, const Mat2& map) {
  const Vec2& n = half_plane.normal;
  return Normalised({map.xx * n.x + map.yx * n.y, map.xy * n.x + map.yy * n.y}, half_plane.offset);
}

}  // namespace ctxrl::eval::oracle::internal
