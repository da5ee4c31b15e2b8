#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "slicing/plane_box.h"

namespace vkvol::slicing {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Independent area: clip a large square in the plane by the box's six half-spaces
// (Sutherland–Hodgman) and measure what is left.
double clipped_square_area(const Box& box, glm::dvec3 normal, double offset) {
  const glm::dvec3 n = glm::normalize(normal);
  const double d = offset / glm::length(normal);
  const glm::dvec3 a = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 u = glm::normalize(glm::cross(n, a)), v = glm::cross(n, u);
  // Centre the square at the box centre's projection onto the plane; 4 diagonals covers the box.
  const glm::dvec3 c = box.center() - (glm::dot(n, box.center()) - d) * n;
  const double s = 4.0 * box.diagonal() + 1.0;
  std::vector<glm::dvec3> poly = {c - s * u - s * v, c + s * u - s * v, c + s * u + s * v,
                                  c - s * u + s * v};
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      // Keep points with sign·(p[axis] − bound) <= 0, counting those within 1e-9·diag of the
      // face as on it (a plane on a face is then kept whole despite rounding in c, u and v).
      const double bound = sign > 0 ? box.max[axis] : box.min[axis];
      const double eps = 1e-9 * box.diagonal();
      auto f = [&](glm::dvec3 p) {
        const double dist = sign * (p[axis] - bound);
        return std::abs(dist) <= eps ? 0.0 : dist;
      };
      std::vector<glm::dvec3> out;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const glm::dvec3 p = poly[i], q = poly[(i + 1) % poly.size()];
        const double fp = f(p), fq = f(q);
        if (fp <= 0.0) out.push_back(p);
        if ((fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0))
          out.push_back(p + (q - p) * (fp / (fp - fq)));
      }
      poly = std::move(out);
      if (poly.empty()) return 0.0;
    }
  }
  return polygon_area(poly);
}

// Checks the contract of intersect_plane_box for one plane; returns the polygon.
std::vector<glm::dvec3> check_polygon(const Box& box, glm::dvec3 normal, double offset) {
  const std::vector<glm::dvec3> poly = intersect_plane_box(box, normal, offset);
  const glm::dvec3 n = glm::normalize(normal);
  const double d = offset / glm::length(normal);
  const double diag = box.diagonal();
  const double tol = 2e-9 * diag;  // corners are snapped to the plane within 1e-9·diag
  EXPECT_TRUE(poly.empty() || poly.size() >= 3);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const glm::dvec3 p = poly[i];
    const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    EXPECT_TRUE(finite);
    if (!finite) continue;
    EXPECT_LE(std::abs(glm::dot(n, p) - d), tol) << "vertex off the plane";
    bool on_face = false;
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(p[a], box.min[a] - tol);
      EXPECT_LE(p[a], box.max[a] + tol);
      on_face |= std::abs(p[a] - box.min[a]) <= tol || std::abs(p[a] - box.max[a]) <= tol;
    }
    EXPECT_TRUE(on_face) << "vertex inside the box, not on its surface";
    // Strictly convex and CCW about n: every turn is to the left, and every vertex lies on the
    // inner side of every edge.
    const glm::dvec3 q = poly[(i + 1) % poly.size()], r = poly[(i + 2) % poly.size()];
    EXPECT_GT(glm::dot(glm::cross(q - p, r - q), n), 0.0) << "turn at vertex " << i + 1;
    for (const glm::dvec3& w : poly)
      EXPECT_GE(glm::dot(glm::cross(q - p, w - p), n), -tol * diag);
  }
  return poly;
}

TEST(PlaneBox, RandomPlanesMatchClippedSquare) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  int polygons = 0;
  double worst_rel = 0.0;
  for (int trial = 0; trial < 10000; ++trial) {
    Box box;
    for (int a = 0; a < 3; ++a) {
      box.min[a] = -10.0 + 20.0 * uni(rng);
      box.max[a] = box.min[a] + 0.01 + 10.0 * uni(rng);
    }
    glm::dvec3 normal;
    do {
      normal = glm::dvec3(uni(rng), uni(rng), uni(rng)) * 2.0 - 1.0;
    } while (glm::length(normal) < 0.1);
    // Every 8th plane has a zero normal component: a plane parallel to a box axis.
    if (trial % 8 == 0) normal[trial % 3] = 0.0;
    normal *= 0.5 + 3.0 * uni(rng);  // the normal need not be unit length
    // A point in the box grown by 20% on each side, so some planes miss.
    glm::dvec3 p;
    for (int a = 0; a < 3; ++a) p[a] = box.min[a] + box.size()[a] * (-0.2 + 1.4 * uni(rng));
    // Degenerate on purpose: every 16th plane passes exactly through a corner, the next one is
    // parallel to a face (on the face itself half the time).
    if (trial % 16 == 1) {
      for (int a = 0; a < 3; ++a) p[a] = uni(rng) < 0.5 ? box.min[a] : box.max[a];
    } else if (trial % 16 == 2) {
      const int axis = trial / 16 % 3;
      normal = glm::dvec3(0.0);
      normal[axis] = uni(rng) < 0.5 ? -1.0 : 2.0;
      if (uni(rng) < 0.5) p[axis] = uni(rng) < 0.5 ? box.min[axis] : box.max[axis];
    }
    const double offset = glm::dot(normal, p);

    const std::vector<glm::dvec3> poly = check_polygon(box, normal, offset);
    const double expect = clipped_square_area(box, normal, offset);
    const double got = polygon_area(poly);
    // 1e-9 relative, with a floor of 1e-12·diag² for slivers at a corner.
    const double scale = box.diagonal() * box.diagonal();
    EXPECT_NEAR(got, expect, 1e-9 * expect + 1e-12 * scale) << "trial " << trial;
    if (expect > 1e-6 * scale) worst_rel = std::max(worst_rel, std::abs(got - expect) / expect);
    polygons += !poly.empty();
  }
  EXPECT_GT(polygons, 8000);  // most planes pass through the box
  EXPECT_LT(worst_rel, 1e-11);
}

TEST(PlaneBox, PlaneThroughCorner) {
  const Box box{{0, 0, 0}, {1, 2, 3}};
  // x + y + z = 0 touches the box only at its min corner; likewise at the max corner.
  EXPECT_TRUE(intersect_plane_box(box, {1, 1, 1}, 0.0).empty());
  EXPECT_TRUE(intersect_plane_box(box, {1, 1, 1}, 6.0).empty());
  // Within the merge tolerance of the corner too.
  EXPECT_TRUE(intersect_plane_box(box, {1, 1, 1}, 1e-12).empty());
}

TEST(PlaneBox, PlaneContainingEdge) {
  const Box box{{0, 0, 0}, {1, 1, 1}};
  // x + y = 0 contains the edge x = y = 0 with the box on one side: no polygon.
  EXPECT_TRUE(intersect_plane_box(box, {1, 1, 0}, 0.0).empty());
  // x = y through the opposite edges (0,0,z) and (1,1,z): a 1 × √2 rectangle.
  const auto poly = check_polygon(box, {1, -1, 0}, 0.0);
  ASSERT_EQ(poly.size(), 4u);
  EXPECT_NEAR(polygon_area(poly), std::sqrt(2.0), 1e-15);
  for (const glm::dvec3& p : poly) {
    EXPECT_EQ(p.x, p.y);                       // corners exactly, not interpolated neighbours
    EXPECT_TRUE(p.z == 0.0 || p.z == 1.0);
  }
}

TEST(PlaneBox, PlaneOnFace) {
  const Box box{{-1, -2, -3}, {1, 2, 3}};
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      glm::dvec3 n(0.0);
      n[axis] = side ? 1.0 : -1.0;  // both orientations, at the min and the max face
      const double coord = side ? box.max[axis] : box.min[axis];
      const auto poly = check_polygon(box, n, n[axis] * coord);
      ASSERT_EQ(poly.size(), 4u);
      const glm::dvec3 size = box.size();
      EXPECT_DOUBLE_EQ(polygon_area(poly), size[(axis + 1) % 3] * size[(axis + 2) % 3]);
      for (const glm::dvec3& p : poly) EXPECT_EQ(p[axis], coord);
    }
  }
}

TEST(PlaneBox, PlaneJustMissing) {
  const Box box{{0, 0, 0}, {1, 1, 1}};
  // Beyond the merge tolerance (1e-9·√3) off a face, a corner and an edge: nothing.
  EXPECT_TRUE(intersect_plane_box(box, {0, 0, 1}, 1.0 + 1e-8).empty());
  EXPECT_TRUE(intersect_plane_box(box, {0, 0, 1}, -1e-8).empty());
  EXPECT_TRUE(intersect_plane_box(box, {1, 1, 1}, 3.0 + 1e-8).empty());
  EXPECT_TRUE(intersect_plane_box(box, {1, 1, 0}, -1e-8).empty());
  // Just inside a face: the full square, slightly in.
  const auto poly = check_polygon(box, {0, 0, 1}, 1.0 - 1e-8);
  ASSERT_EQ(poly.size(), 4u);
  EXPECT_NEAR(polygon_area(poly), 1.0, 1e-15);
}

TEST(PlaneBox, PlaneThroughThreeCorners) {
  const Box box{{0, 0, 0}, {2, 2, 2}};
  // x + y + z = 2 passes through (2,0,0), (0,2,0), (0,0,2): an equilateral triangle of side 2√2.
  const auto poly = check_polygon(box, {1, 1, 1}, 2.0);
  ASSERT_EQ(poly.size(), 3u);
  const double side = 2.0 * std::sqrt(2.0);
  EXPECT_NEAR(polygon_area(poly), std::sqrt(3.0) / 4.0 * side * side, 1e-14);
  for (const glm::dvec3& p : poly) EXPECT_EQ(p.x + p.y + p.z, 2.0);
}

TEST(PlaneBox, HexagonCut) {
  const Box box{{-1, -1, -1}, {1, 1, 1}};
  // Through the centre with normal (1,1,1): a regular hexagon through the 6 edge midpoints,
  // side √2, area (3√3/2)·2 = 3√3.
  const auto poly = check_polygon(box, {1, 1, 1}, 0.0);
  ASSERT_EQ(poly.size(), 6u);
  EXPECT_NEAR(polygon_area(poly), 3.0 * std::sqrt(3.0), 1e-14);
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(glm::length(poly[i] - poly[(i + 1) % 6]), std::sqrt(2.0), 1e-15);
  // Reversing the normal reverses the winding.
  const auto back = check_polygon(box, {-1, -1, -1}, 0.0);
  EXPECT_EQ(back.size(), 6u);
}

TEST(PlaneBox, ZeroThicknessBox) {
  const Box box{{0, 0, 1}, {2, 3, 1}};  // flat in z
  // The plane containing it gives the rectangle; a plane crossing it gives a segment: none.
  const auto poly = check_polygon(box, {0, 0, 1}, 1.0);
  ASSERT_EQ(poly.size(), 4u);
  EXPECT_DOUBLE_EQ(polygon_area(poly), 6.0);
  EXPECT_TRUE(intersect_plane_box(box, {1, 0, 0}, 1.0).empty());
  EXPECT_TRUE(intersect_plane_box(box, {1, 1, 1}, 3.0).empty());
  EXPECT_TRUE(intersect_plane_box(box, {0, 0, 1}, 1.5).empty());
  // A box flat in two axes (a segment) and in all three (a point).
  EXPECT_TRUE(intersect_plane_box(Box{{0, 0, 0}, {1, 0, 0}}, {1, 0, 0}, 0.5).empty());
  EXPECT_TRUE(intersect_plane_box(Box{{1, 1, 1}, {1, 1, 1}}, {0, 0, 1}, 1.0).empty());
}

TEST(PlaneBox, BadPlanesGiveNothing) {
  const Box box{{0, 0, 0}, {1, 1, 1}};
  EXPECT_TRUE(intersect_plane_box(box, {0, 0, 0}, 0.5).empty());
  EXPECT_TRUE(intersect_plane_box(box, {NAN, 0, 1}, 0.5).empty());
  EXPECT_TRUE(intersect_plane_box(box, {0, 0, 1}, INFINITY).empty());
}

TEST(PlaneBox, FarFromOriginKeepsPrecision) {
  // A unit box 1e6 away: the hexagon's area must not lose digits to the offset.
  const glm::dvec3 o(1e6, -2e6, 3e6);
  const Box box{o - 1.0, o + 1.0};
  const auto poly = check_polygon(box, {1, 1, 1}, glm::dot(glm::dvec3(1.0), o));
  ASSERT_EQ(poly.size(), 6u);
  EXPECT_NEAR(polygon_area(poly), 3.0 * std::sqrt(3.0), 1e-8);
}

TEST(PlaneBox, PolygonAreaOfRegularPolygon) {
  // A regular 12-gon of circumradius 2 in a tilted plane: area = (n/2)·R²·sin(2π/n).
  const glm::dvec3 u = glm::normalize(glm::dvec3(1, 2, 3));
  const glm::dvec3 v = glm::normalize(glm::cross(u, glm::dvec3(0, 0, 1)));
  std::vector<glm::dvec3> poly;
  for (int i = 0; i < 12; ++i)
    poly.push_back(glm::dvec3(5, 5, 5) +
                   2.0 * (std::cos(i * kPi / 6) * u + std::sin(i * kPi / 6) * v));
  EXPECT_NEAR(polygon_area(poly), 6.0 * 4.0 * std::sin(kPi / 6), 1e-13);
  EXPECT_EQ(polygon_area({}), 0.0);
}

}  // namespace
}  // namespace vkvol::slicing
