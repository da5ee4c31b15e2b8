// Cutting slice polygons by half-spaces: the kept part, nothing more, without slivers where a
// plane runs through a corner or along an edge.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slicing/clip.h"
#include "slicing/plane_box.h"
#include "vkvol/render_settings.h"

namespace vkvol::slicing {
namespace {

const std::vector<glm::dvec3> kSquare = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};  // CCW about +z

double signed_area_z(const std::vector<glm::dvec3>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const glm::dvec3& u = p[i];
    const glm::dvec3& v = p[(i + 1) % p.size()];
    a += u.x * v.y - v.x * u.y;
  }
  return 0.5 * a;
}

TEST(ClipPolygon, DiagonalThroughTwoCornersKeepsHalfWithTheWinding) {
  const ClipPlane below{{1.0, -1.0, 0.0}, 0.0};  // x - y >= 0
  const std::vector<glm::dvec3> kept = clip_polygon(kSquare, {&below, 1}, 1e-12);
  ASSERT_EQ(kept.size(), 3u) << "no duplicate vertex at the corners the plane runs through";
  EXPECT_NEAR(signed_area_z(kept), 0.5, 1e-12);
}

TEST(ClipPolygon, PlanesAlongAnEdgeOrThroughACornerOnly) {
  const ClipPlane along_keep{{0.0, 1.0, 0.0}, 0.0};  // y >= 0: the edge y = 0 lies on it
  EXPECT_NEAR(polygon_area(clip_polygon(kSquare, {&along_keep, 1}, 1e-12)), 1.0, 1e-12);
  const ClipPlane along_drop{{0.0, -1.0, 0.0}, 0.0};  // y <= 0: only that edge, no area
  EXPECT_LT(clip_polygon(kSquare, {&along_drop, 1}, 1e-12).size(), 3u);
  const ClipPlane corner_drop{{-1.0, -1.0, 0.0}, 0.0};  // x + y <= 0: only the corner (0, 0)
  EXPECT_LT(clip_polygon(kSquare, {&corner_drop, 1}, 1e-12).size(), 3u);
  const ClipPlane corner_keep{{1.0, 1.0, 0.0}, 0.0};
  EXPECT_EQ(clip_polygon(kSquare, {&corner_keep, 1}, 1e-12).size(), 4u);
  // A plane within the tolerance of a vertex counts as through it.
  const ClipPlane near_corner{{1.0, 1.0, 0.0}, -1e-14};
  EXPECT_EQ(clip_polygon(kSquare, {&near_corner, 1}, 1e-12).size(), 4u);
}

// Random cuts of random slices through a box: each kept vertex lies in every half-space, and a
// plane and its opposite split the area exactly.
TEST(ClipPolygon, OppositeHalfSpacesSplitTheArea) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Box box{{-1, -1, -1}, {1, 1, 1}};
  for (int trial = 0; trial < 500; ++trial) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
    const std::vector<glm::dvec3> slice = intersect_plane_box(box, n, 0.5 * u(rng));
    if (slice.size() < 3) continue;
    const glm::dvec3 cn = glm::dvec3(u(rng), u(rng), u(rng));
    const double offset = 0.5 * u(rng);
    const ClipPlane keep{cn, offset}, other{-cn, -offset};
    const std::vector<glm::dvec3> a = clip_polygon(slice, {&keep, 1}, 1e-12);
    const std::vector<glm::dvec3> b = clip_polygon(slice, {&other, 1}, 1e-12);
    for (const glm::dvec3& p : a) EXPECT_GE(keep.distance(p), -1e-9);
    for (const glm::dvec3& p : b) EXPECT_GE(other.distance(p), -1e-9);
    EXPECT_NEAR(polygon_area(a) + polygon_area(b), polygon_area(slice), 1e-9) << "trial " << trial;
  }
}

TEST(ClipHalfSpaces, CropFacesAndPlanesNormalised) {
  RenderSettings s;
  s.crop = CropBox{{0, 1, 2}, {3, 4, 5}};
  s.clip_planes = {{{0.0, 0.0, 2.0}, -2.0}};  // z >= 1
  const std::vector<ClipPlane> h = s.clip_half_spaces();
  ASSERT_EQ(h.size(), 7u);
  EXPECT_DOUBLE_EQ(h[6].distance({0, 0, 3}), 2.0) << "unit normal: distances in world units";
  for (const ClipPlane& c : h) EXPECT_GE(c.distance({1, 2, 3}), 0.0);
  EXPECT_LT(h[0].distance({-0.5, 2, 3}), 0.0);
  EXPECT_TRUE(s.validate().ok());
  s.crop->max.y = 1.0;
  EXPECT_FALSE(s.validate().ok()) << "min < max on every axis";
  s.crop.reset();
  s.clip_planes = {{{0.0, 0.0, 0.0}, 1.0}};
  EXPECT_FALSE(s.validate().ok()) << "a zero normal";
  s.clip_planes.assign(RenderSettings::kMaxClipPlanes + 1, ClipPlane{});
  EXPECT_FALSE(s.validate().ok()) << "too many planes";
}

}  // namespace
}  // namespace vkvol::slicing
