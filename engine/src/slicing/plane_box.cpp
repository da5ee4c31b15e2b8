#include "slicing/plane_box.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace vkvol::slicing {

namespace {

// The 12 edges as corner pairs: 4 along x, 4 along y, 4 along z.
constexpr std::array<std::array<int, 2>, 12> kEdges = {{
    {0, 1}, {2, 3}, {4, 5}, {6, 7},
    {0, 2}, {1, 3}, {4, 6}, {5, 7},
    {0, 4}, {1, 5}, {2, 6}, {3, 7},
}};

// Any unit vector perpendicular to the unit vector n: cross with the axis n is least aligned with.
glm::dvec3 perpendicular(glm::dvec3 n) {
  const glm::dvec3 a = glm::abs(n);
  const glm::dvec3 axis = (a.x <= a.y && a.x <= a.z) ? glm::dvec3(1, 0, 0)
                          : (a.y <= a.z)             ? glm::dvec3(0, 1, 0)
                                                     : glm::dvec3(0, 0, 1);
  return glm::normalize(glm::cross(n, axis));
}

}  // namespace

std::vector<glm::dvec3> intersect_plane_box(const Box& box, glm::dvec3 normal, double offset) {
  const double len = glm::length(normal);
  if (!(len > 0.0) || !std::isfinite(len) || !std::isfinite(offset)) return {};
  const glm::dvec3 n = normal / len;
  const double d0 = offset / len;

  const double diag = box.diagonal();
  if (!(diag > 0.0) || !std::isfinite(diag)) return {};
  const double tol = 1e-9 * diag;

  // Signed distances, snapped to exactly 0 within tol: a corner on the plane then yields that
  // corner itself, never two near-duplicates interpolated on its edges.
  std::array<double, 8> dist;
  std::array<int, 8> side;
  int positive = 0, negative = 0;
  for (int c = 0; c < 8; ++c) {
    dist[c] = glm::dot(n, box.corner(c)) - d0;
    side[c] = dist[c] > tol ? 1 : (dist[c] < -tol ? -1 : 0);
    positive += side[c] > 0;
    negative += side[c] < 0;
  }
  if (positive == 8 || negative == 8) return {};  // the plane misses the box

  std::vector<glm::dvec3> points;
  points.reserve(12);
  auto add = [&](glm::dvec3 p) {
    for (const glm::dvec3& q : points)
      if (glm::length(p - q) <= tol) return;
    points.push_back(p);
  };
  for (int c = 0; c < 8; ++c)
    if (side[c] == 0) add(box.corner(c));
  for (const auto& e : kEdges) {
    const int a = e[0], b = e[1];
    if (side[a] * side[b] >= 0) continue;  // no strict sign change along this edge
    // |dist[a] - dist[b]| > 2·tol here, so t is well conditioned; clamping keeps the point on
    // the edge, and the two coordinates the edge does not vary stay exactly on the box.
    const double t = std::clamp(dist[a] / (dist[a] - dist[b]), 0.0, 1.0);
    const glm::dvec3 pa = box.corner(a), pb = box.corner(b);
    glm::dvec3 p = pa;
    for (int k = 0; k < 3; ++k)
      if (pa[k] != pb[k]) p[k] = pa[k] + t * (pb[k] - pa[k]);
    add(p);
  }
  if (points.size() < 3) return {};

  // Sort by angle about the centroid in the basis (u, v, n), which is right-handed, so increasing
  // angle is counter-clockwise seen from the side n points to.
  glm::dvec3 centroid(0.0);
  for (const glm::dvec3& p : points) centroid += p;
  centroid /= double(points.size());
  const glm::dvec3 u = perpendicular(n);
  const glm::dvec3 v = glm::cross(n, u);
  std::vector<std::pair<double, glm::dvec3>> keyed;
  keyed.reserve(points.size());
  for (const glm::dvec3& p : points) {
    const glm::dvec3 r = p - centroid;
    keyed.emplace_back(std::atan2(glm::dot(r, v), glm::dot(r, u)), p);
  }
  std::sort(keyed.begin(), keyed.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });

  // Drop vertices within tol of the line through their neighbours (a box of zero thickness or a
  // plane grazing an edge can produce them); what remains is strictly convex.
  std::vector<glm::dvec3> poly;
  poly.reserve(keyed.size());
  for (const auto& k : keyed) poly.push_back(k.second);
  bool removed = true;
  while (removed && poly.size() >= 3) {
    removed = false;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const glm::dvec3& prev = poly[(i + poly.size() - 1) % poly.size()];
      const glm::dvec3& next = poly[(i + 1) % poly.size()];
      const double base = glm::length(next - prev);
      const double twice_area = glm::dot(glm::cross(poly[i] - prev, next - poly[i]), n);
      if (twice_area <= tol * base) {  // height over the base <= tol, or a reflex turn
        poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(i));
        removed = true;
        break;
      }
    }
  }
  if (poly.size() < 3) return {};
  return poly;
}

double polygon_area(const std::vector<glm::dvec3>& polygon) {
  if (polygon.size() < 3) return 0.0;
  // Newell's vector area, relative to the first vertex to keep far-from-origin polygons accurate.
  glm::dvec3 sum(0.0);
  const glm::dvec3 o = polygon[0];
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i)
    sum += glm::cross(polygon[i] - o, polygon[i + 1] - o);
  return 0.5 * glm::length(sum);
}

}  // namespace vkvol::slicing
