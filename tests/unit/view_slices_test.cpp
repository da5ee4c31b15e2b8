#include <gtest/gtest.h>

#include <cmath>

#include "slicing/plane_box.h"
#include "slicing/view_slices.h"
#include "vkvol/render_settings.h"

namespace vkvol::slicing {
namespace {

// Looking down −z at the unit cube from z = 5: depths of the cube run over [4, 5].
Camera camera_down_z() {
  Camera cam;
  cam.position = {0.5, 0.5, 5.0};
  cam.target = {0.5, 0.5, 0.0};
  return cam;
}

const Box kUnitBox{{0, 0, 0}, {1, 1, 1}};

TEST(ViewSlices, EvenSlicesAtIntervalCentres) {
  const SlicePlan plan = plan_view_slices(kUnitBox, camera_down_z(), {0.1, 100.0}, 4, 0.0);
  ASSERT_EQ(plan.depths.size(), 4u);
  EXPECT_DOUBLE_EQ(plan.spacing_world, 0.25);
  EXPECT_NEAR(plan.axis.z, -1.0, 1e-15);
  const double expect[4] = {4.875, 4.625, 4.375, 4.125};  // back to front
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(plan.depths[i], expect[i], 1e-14);
}

TEST(ViewSlices, OrderAndSpacingOblique) {
  Camera cam;
  cam.position = {3.0, -2.0, 4.0};
  cam.target = {0.3, 0.6, 0.4};
  const Box box{{-0.5, 0.0, 0.2}, {1.0, 1.5, 0.8}};
  const SlicePlan plan = plan_view_slices(box, cam, {0.01, 100.0}, 100, 0.0);
  ASSERT_EQ(plan.depths.size(), 100u);
  for (std::size_t i = 1; i < plan.depths.size(); ++i) {
    EXPECT_LT(plan.depths[i], plan.depths[i - 1]);
    EXPECT_NEAR(plan.depths[i - 1] - plan.depths[i], plan.spacing_world, 1e-12);
  }
  // The planes cover the box depth range, half a spacing in from each end.
  const std::vector<glm::vec3> tris = triangulate_slices(box, plan);
  EXPECT_EQ(tris.size() % 3, 0u);
  EXPECT_GE(tris.size(), 100u * 3u);
}

TEST(ViewSlices, CameraAlongAxisGivesSquares) {
  const SlicePlan plan = plan_view_slices(kUnitBox, camera_down_z(), {0.1, 100.0}, 8, 0.0);
  const std::vector<glm::vec3> tris = triangulate_slices(kUnitBox, plan);
  ASSERT_EQ(tris.size(), 8u * 2u * 3u);  // each slice a square: two triangles
  for (std::size_t s = 0; s < 8; ++s) {
    double area = 0.0;
    for (std::size_t t = 0; t < 2; ++t) {
      const std::size_t i = s * 6 + t * 3;
      const glm::dvec3 a(tris[i]), b(tris[i + 1]), c(tris[i + 2]);
      // Every vertex on its plane (float positions), and the triangle CCW about the view axis.
      for (const glm::dvec3& p : {a, b, c}) EXPECT_NEAR(5.0 - p.z, plan.depths[s], 1e-6);
      const double signed_area = 0.5 * glm::dot(glm::cross(b - a, c - a), plan.axis);
      EXPECT_GT(signed_area, 0.0);
      area += signed_area;
    }
    EXPECT_NEAR(area, 1.0, 1e-6);
  }
}

TEST(ViewSlices, TriangleAreasMatchPolygons) {
  Camera cam;
  cam.position = {-2.0, 3.0, 2.5};
  cam.target = {0.5, 0.5, 0.5};
  const SlicePlan plan = plan_view_slices(kUnitBox, cam, {0.01, 100.0}, 16, 0.0);
  const std::vector<glm::vec3> tris = triangulate_slices(kUnitBox, plan);
  double total = 0.0, expect = 0.0;
  for (std::size_t i = 0; i < tris.size(); i += 3)
    total += 0.5 * glm::length(glm::cross(glm::dvec3(tris[i + 1] - tris[i]),
                                          glm::dvec3(tris[i + 2] - tris[i])));
  for (double d : plan.depths)
    expect += polygon_area(
        intersect_plane_box(kUnitBox, plan.axis, glm::dot(plan.axis, plan.eye) + d));
  EXPECT_GT(expect, 16 * 0.5);
  EXPECT_NEAR(total, expect, 1e-5 * expect);  // float positions
}

TEST(ViewSlices, NearPlaneClipsWithEyeInsideBox) {
  Camera cam;
  cam.position = {0.5, 0.5, 0.5};
  cam.target = {0.5, 0.5, -1.0};
  const ClipRange clip = clip_range(cam, kUnitBox);
  ASSERT_GT(clip.near_plane, 0.0);
  const SlicePlan plan = plan_view_slices(kUnitBox, cam, clip, 64, 0.0);
  ASSERT_EQ(plan.depths.size(), 64u);
  for (double d : plan.depths) {
    EXPECT_GT(d, clip.near_plane);
    EXPECT_LT(d, 0.5);  // the box's far face is 0.5 ahead
  }
  EXPECT_NEAR(plan.spacing_world, (0.5 - clip.near_plane) / 64, 1e-15);
  // With a sample distance, no plane is behind near either.
  const SlicePlan fixed = plan_view_slices(kUnitBox, cam, clip, 0, 0.01);
  ASSERT_FALSE(fixed.depths.empty());
  EXPECT_GT(fixed.depths.back(), clip.near_plane);
  EXPECT_LT(fixed.depths.front(), 0.5);
}

TEST(ViewSlices, SampleDistanceAnchoredToMultiples) {
  const double d = 0.03;
  for (double shift : {0.0, 0.001, 0.0137, 0.029}) {
    Camera cam = camera_down_z();
    cam.position.z += shift;
    const SlicePlan plan = plan_view_slices(kUnitBox, cam, {0.1, 100.0}, 0, d);
    const double lo = 4.0 + shift, hi = 5.0 + shift;
    // Every multiple of d strictly inside (lo, hi), and nothing else.
    const int expect = int(std::ceil(hi / d) - std::floor(lo / d) - 1);
    ASSERT_EQ(int(plan.depths.size()), expect) << "shift " << shift;
    EXPECT_DOUBLE_EQ(plan.spacing_world, d);
    for (double depth : plan.depths) {
      EXPECT_NEAR(depth / d, std::round(depth / d), 1e-9);
      EXPECT_GT(depth, lo);
      EXPECT_LT(depth, hi);
    }
    EXPECT_GT(plan.depths.front() + d, hi);
    EXPECT_LT(plan.depths.back() - d, lo);
  }
}

TEST(ViewSlices, AbsurdCountsAreCapped) {
  // 1e-9 spacing across a unit box would be 1e9 planes: the spacing becomes a multiple of it.
  const SlicePlan plan = plan_view_slices(kUnitBox, camera_down_z(), {0.1, 100.0}, 0, 1e-9);
  ASSERT_FALSE(plan.depths.empty());
  EXPECT_LE(plan.depths.size(), std::size_t(RenderSettings::kMaxSlices));
  EXPECT_GE(plan.depths.size(), std::size_t(RenderSettings::kMaxSlices) * 9 / 10);
  EXPECT_NEAR(plan.spacing_world / 1e-9, std::round(plan.spacing_world / 1e-9), 1e-6);
  EXPECT_GT(plan.depths.front() + plan.spacing_world, 5.0);  // still covers the whole range
  EXPECT_LT(plan.depths.back() - plan.spacing_world, 4.0);
  const SlicePlan many = plan_view_slices(kUnitBox, camera_down_z(), {0.1, 100.0}, 1 << 30, 0.0);
  EXPECT_EQ(many.depths.size(), std::size_t(RenderSettings::kMaxSlices));
  EXPECT_TRUE(plan_view_slices(kUnitBox, camera_down_z(), {0.1, 100.0}, 0, 1e-300).depths.size() <=
              std::size_t(RenderSettings::kMaxSlices));
}

TEST(ViewSlices, EmptyWhenOutsideClipRange) {
  Camera cam = camera_down_z();
  // Far before the box, then near past it.
  EXPECT_TRUE(plan_view_slices(kUnitBox, cam, {0.1, 3.9}, 16, 0.0).depths.empty());
  EXPECT_TRUE(plan_view_slices(kUnitBox, cam, {5.1, 9.0}, 16, 0.0).depths.empty());
  cam.target = {0.5, 0.5, 10.0};  // looking away
  EXPECT_TRUE(plan_view_slices(kUnitBox, cam, {0.1, 100.0}, 16, 0.0).depths.empty());
  EXPECT_TRUE(plan_view_slices(kUnitBox, camera_down_z(), {0.1, 100.0}, 0, 0.0).depths.empty());
  // Thinner than one sample distance with no multiple inside: no planes, no garbage.
  EXPECT_TRUE(plan_view_slices(kUnitBox, camera_down_z(), {0.1, 100.0}, 0, 10.0).depths.empty());
}

TEST(ViewSlices, PartialClipKeepsRangeInside) {
  // Near and far cut the box: planes only in [4.25, 4.75].
  const SlicePlan plan = plan_view_slices(kUnitBox, camera_down_z(), {4.25, 4.75}, 10, 0.0);
  ASSERT_EQ(plan.depths.size(), 10u);
  EXPECT_NEAR(plan.spacing_world, 0.05, 1e-15);
  EXPECT_NEAR(plan.depths.front(), 4.725, 1e-14);
  EXPECT_NEAR(plan.depths.back(), 4.275, 1e-14);
}

}  // namespace
}  // namespace vkvol::slicing
