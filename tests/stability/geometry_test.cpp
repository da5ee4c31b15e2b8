// Plane/box degeneracies, first as geometry, then through the whole renderer: a correct polygon
// or none, never garbage, and a rendered image that matches the reference.
#include <gtest/gtest.h>

#include <cmath>

#include "slicing/plane_box.h"
#include "stability_support.h"

namespace vkvol::stability {
namespace {

using slicing::intersect_plane_box;
using slicing::polygon_area;

const Box kUnit{{0, 0, 0}, {1, 1, 1}};

// Convex, counter-clockwise about n, on the plane and inside the box, within `tol`.
void expect_valid_polygon(const std::vector<glm::dvec3>& poly, const Box& box, glm::dvec3 n, double d,
                          const std::string& what) {
  const double tol = 1e-9 * std::max(box.diagonal(), 1.0);
  n = glm::normalize(n);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const glm::dvec3 a = poly[i], b = poly[(i + 1) % poly.size()], c = poly[(i + 2) % poly.size()];
    EXPECT_NEAR(glm::dot(n, a), d, tol) << what << ": vertex off the plane";
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(a[k], box.min[k] - tol) << what;
      EXPECT_LE(a[k], box.max[k] + tol) << what;
    }
    EXPECT_GT(glm::dot(glm::cross(b - a, c - b), n), 0.0) << what << ": not strictly convex CCW at " << i;
  }
}

// A plane through exactly one corner (and tilted off it by ±ε): no polygon at the corner, a
// tiny triangle just inside, never three near-duplicates.
TEST(StabilityGeometry, PlaneThroughCorner) {
  const glm::dvec3 n = glm::normalize(glm::dvec3(1, 1, 1));
  EXPECT_TRUE(intersect_plane_box(kUnit, n, 0.0).empty());
  EXPECT_TRUE(intersect_plane_box(kUnit, n, std::sqrt(3.0)).empty());
  for (double eps : {1e-12, 1e-8, 1e-4}) {
    const auto poly = intersect_plane_box(kUnit, n, eps);
    // Below the merge tolerance the triangle may collapse to nothing; above it, a triangle.
    if (eps > 1e-8) {
      ASSERT_EQ(poly.size(), 3u) << "eps " << eps;
      expect_valid_polygon(poly, kUnit, n, eps, "corner+" + std::to_string(eps));
      // Equilateral triangle of side eps·√6: area (√3/4)·6ε² = (3√3/2)·ε².
      EXPECT_NEAR(polygon_area(poly), 1.5 * std::sqrt(3.0) * eps * eps, 1e-6 * eps * eps);
    }
    EXPECT_LE(poly.size(), 3u);
  }
  // The plane through the corner (1,0,0) and the two corners diagonal to it: a triangle.
  const glm::dvec3 m{-1, 1, 1};
  const auto tri = intersect_plane_box(kUnit, m, 1.0);  // through (0,1,0),(0,0,1),(1,1,1)
  ASSERT_EQ(tri.size(), 3u);
  expect_valid_polygon(tri, kUnit, m, 1.0 / std::sqrt(3.0), "corner triangle");
}

// A plane containing an edge: the diagonal rectangle, exactly 4 vertices, area √2.
TEST(StabilityGeometry, PlaneAlongEdge) {
  const glm::dvec3 n = glm::normalize(glm::dvec3(1, -1, 0));
  const auto poly = intersect_plane_box(kUnit, n, 0.0);
  ASSERT_EQ(poly.size(), 4u);
  expect_valid_polygon(poly, kUnit, n, 0.0, "diagonal");
  EXPECT_NEAR(polygon_area(poly), std::sqrt(2.0), 1e-12);
  // The same plane moved onto the opposite edges only touches the box in an edge: no polygon.
  EXPECT_TRUE(intersect_plane_box(kUnit, glm::dvec3(1, 1, 0), 0.0).empty());
  EXPECT_TRUE(intersect_plane_box(kUnit, glm::dvec3(1, 1, 0), 2.0).empty());
}

// A plane coincident with a face gives that face (or nothing), never a sliver; just inside it
// gives the full square.
TEST(StabilityGeometry, PlaneOnFace) {
  for (double d : {0.0, 1.0}) {
    const auto face = intersect_plane_box(kUnit, {0, 0, 1}, d);
    EXPECT_TRUE(face.empty() || face.size() == 4u) << d;
    if (face.size() == 4u) {
      EXPECT_NEAR(polygon_area(face), 1.0, 1e-12);
    }
  }
  const auto inside = intersect_plane_box(kUnit, {0, 0, 1}, 1.0 - 1e-7);
  ASSERT_EQ(inside.size(), 4u);
  EXPECT_NEAR(polygon_area(inside), 1.0, 1e-12);
}

// A plane just missing the box, and one grazing it within the merge tolerance: empty.
TEST(StabilityGeometry, PlaneTangent) {
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.3, 0.5, 0.8));
  const double far_corner = glm::dot(n, glm::dvec3(1, 1, 1));
  EXPECT_TRUE(intersect_plane_box(kUnit, n, far_corner + 1e-6).empty());
  EXPECT_TRUE(intersect_plane_box(kUnit, n, far_corner + 1e-12).empty());
  EXPECT_TRUE(intersect_plane_box(kUnit, n, -1e-12).empty());
}

// A box of zero thickness on one axis has no volume: every plane crossing it gives a segment,
// which is no polygon; a plane containing it gives the flat square or nothing, never NaN.
TEST(StabilityGeometry, ZeroThicknessBox) {
  const Box flat{{0, 0, 0.5}, {1, 1, 0.5}};
  for (glm::dvec3 n : {glm::dvec3(1, 0, 0), glm::dvec3(1, 1, 1), glm::dvec3(0.2, -0.7, 0.1)}) {
    for (double t : {0.1, 0.5, 0.9}) {
      const auto poly = intersect_plane_box(flat, n, glm::dot(glm::normalize(n), glm::dvec3(t, t, 0.5)) *
                                                         glm::length(n));
      EXPECT_TRUE(poly.empty()) << "a segment must not become a polygon (" << poly.size() << " vertices)";
    }
  }
  const auto in_plane = intersect_plane_box(flat, {0, 0, 1}, 0.5);
  for (const auto& p : in_plane) EXPECT_TRUE(std::isfinite(p.x + p.y + p.z));
  // A point box.
  const Box point{{1, 2, 3}, {1, 2, 3}};
  EXPECT_TRUE(intersect_plane_box(point, {0, 0, 1}, 3.0).empty());
}

// Through the renderer: viewing a constant cube along (1,1,0) with slice planes landing on its
// vertical edges, and along z with planes on its faces. The image matches the reference to the
// bound and has no seams (no pixel brighter than the analytic maximum).
TEST_F(StabilityTest, SlicesThroughEdgesAndFacesMatchReference) {
  const Volume cube = unit_cube(8);
  const TransferFunction tf = uniform_tf(0.3, 0.25);
  struct Case {
    const char* name;
    glm::dvec3 dir;
    double sample_distance;
    double bound;
  };
  // Fitted ortho eye is 2r = √3 from the centre; the centre's depth is √3, so multiples of
  // √3/16 (edges) and 1/16 + √3 offsets put planes through edges and faces respectively.
  // Bounds: a hard-edged cube seen obliquely has chord lengths quantised to the plane spacing
  // at its silhouette, an O(d) error of slicing itself (~1.3% here with the planes shifted off).
  const Case cases[] = {{"along (1,1,0), planes through edges", {1, 1, 0}, std::sqrt(3.0) / 64, 3e-2},
                        {"along z, planes on faces", {0, 0, -1}, 1.0 / 64, 1e-5},
                        {"along (1,1,1), planes through corners", {1, 1, 1}, std::sqrt(3.0) / 96, 3e-2}};
  for (const Case& c : cases) {
    const Camera camera = ortho_view(cube.bounds(), c.dir);
    RenderSettings settings = small_settings(32);
    settings.sample_distance_world = c.sample_distance;
    const Image image = gpu(cube, tf, camera, settings);
    expect_sane(image, c.name);
    const Image ref = reference(cube, tf, camera, settings, 0.002);
    const double err = compare_images(image, ref).relative_rmse;
    // The same view with the planes shifted off the degenerate positions by a third of a spacing:
    // a degenerate plane must not make the image worse than an ordinary one.
    RenderSettings shifted = settings;
    shifted.sample_distance_world = c.sample_distance * (1.0 + 1.0 / 3.0 / 64.0);
    const double err_shifted = compare_images(gpu(cube, tf, camera, shifted), ref).relative_rmse;
    VKVOL_MEASURED("%s: relative RMSE %.3e, planes shifted off %.3e (bound %.0e)\n", c.name, err, err_shifted,
                   c.bound);
    EXPECT_LT(err, c.bound) << c.name;
    EXPECT_LT(err, 1.5 * err_shifted + 1e-6) << c.name;
    // The longest chord of the unit cube is √3: no pixel may be more opaque than that slab.
    EXPECT_LE(max_alpha(image), correct_opacity(0.3, 0.25, std::sqrt(3.0)) + 1e-5) << c.name;
  }
}

// A volume one sample thick has a box of zero thickness: nothing to integrate, so the image is
// the background everywhere, from every direction, on the GPU and the reference alike.
TEST_F(StabilityTest, ZeroThicknessBoxRendersBackground) {
  const Volume flat = test::constant_volume({16, 16, 1}, 0.5, glm::dvec3(1.0 / 15));
  const TransferFunction tf = uniform_tf(0.9, 0.05);
  for (glm::dvec3 dir : {glm::dvec3(0, 0, -1), glm::dvec3(1, 0, 0), glm::dvec3(0.3, 0.4, -1)}) {
    RenderSettings settings = small_settings(16, 64);
    settings.background = {0.25, 0.5, 0.75, 1.0};
    const Camera camera = Camera::fit(flat.bounds(), dir, Projection::Perspective, 1.0);
    const Image image = gpu(flat, tf, camera, settings);
    expect_sane(image, "flat box");
    const Image ref = reference(flat, tf, camera, settings, 0.01);
    EXPECT_LT(compare_images(image, ref).max_abs[3], 1e-6);
    EXPECT_FLOAT_EQ(image.pixel(8, 8).b, 0.75f);
  }
}

}  // namespace
}  // namespace vkvol::stability
