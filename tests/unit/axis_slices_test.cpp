#include <gtest/gtest.h>

#include <cmath>

#include "slicing/axis_slices.h"

namespace vkvol::slicing {
namespace {

glm::dvec3 about_y(double deg) {  // from looking down −z (0°) towards +x (90°)
  const double r = deg * 3.14159265358979323846 / 180.0;
  return {std::sin(r), 0.0, -std::cos(r)};
}

TEST(AxisSlices, StackAlongEachAxis) {
  EXPECT_EQ(choose_stack_axis({1, 0, 0}), 0);
  EXPECT_EQ(choose_stack_axis({0, -1, 0}), 1);
  EXPECT_EQ(choose_stack_axis({0, 0, 1}), 2);
  EXPECT_EQ(choose_stack_axis({-0.1, 0.2, -0.9}), 2);
  EXPECT_EQ(choose_stack_axis({0.5, -0.6, 0.3}), 1);
  EXPECT_EQ(choose_stack_axis({-0.7, 0.6, 0.3}), 0);
}

TEST(AxisSlices, StackBetweenAxesSwitchesAt45Degrees) {
  EXPECT_EQ(choose_stack_axis(about_y(44.9)), 2);
  EXPECT_EQ(choose_stack_axis(about_y(45.1)), 0);
  // sin and cos of 45° differ in the last bit; the tie band makes them a tie all the same.
  EXPECT_EQ(choose_stack_axis(about_y(45.0)), 0);
  EXPECT_EQ(choose_stack_axis({0.0, std::sin(0.25 * M_PI), -std::cos(0.25 * M_PI)}), 1);
}

TEST(AxisSlices, ExactTiesPreferXThenYThenZ) {
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0})
      for (double sz : {-1.0, 1.0}) {
        EXPECT_EQ(choose_stack_axis({sx, sy, sz}), 0);
        EXPECT_EQ(choose_stack_axis({sx, 0.0, sz}), 0);
        EXPECT_EQ(choose_stack_axis({sx, sy, 0.0}), 0);
        EXPECT_EQ(choose_stack_axis({0.0, sy, sz}), 1);
      }
  // Repeated calls agree (no state, no randomness), and degenerate input falls back to z.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(choose_stack_axis({0.3, -0.3, 0.3}), 0);
  EXPECT_EQ(choose_stack_axis({0, 0, 0}), 2);
  EXPECT_EQ(choose_stack_axis({NAN, 1, 0}), 2);
}

const Box kBox{{0, 0, 0}, {1, 2, 3}};  // spacing 1/8, 2/8, 3/8 with 9 samples per axis

TEST(AxisSlices, EveryPlaneBackToFront) {
  const AxisSlicePlan plan = plan_axis_slices(kBox, {9, 9, 9}, {0.1, 0.2, -1.0}, 256, 0.0);
  EXPECT_EQ(plan.axis, 2);
  EXPECT_EQ(plan.stride, 1);
  EXPECT_DOUBLE_EQ(plan.spacing_world, 3.0 / 8.0);
  ASSERT_EQ(plan.slices.size(), 9u);
  // Looking down −z: the back is z = 0, drawn first.
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(plan.slices[i].layer, i);
    EXPECT_DOUBLE_EQ(plan.slices[i].position_world, i * 3.0 / 8.0);
  }
  double total = 0.0;
  for (const AxisSlice& s : plan.slices) total += s.thickness_world;
  EXPECT_NEAR(total, 3.0, 1e-12) << "slabs tile the box";
  EXPECT_DOUBLE_EQ(plan.slices.front().thickness_world, 3.0 / 16.0);
  EXPECT_DOUBLE_EQ(plan.slices[4].thickness_world, 3.0 / 8.0);

  const AxisSlicePlan reversed = plan_axis_slices(kBox, {9, 9, 9}, {0.0, 1.0, 0.0}, 256, 0.0);
  EXPECT_EQ(reversed.axis, 1);
  ASSERT_EQ(reversed.slices.size(), 9u);
  EXPECT_EQ(reversed.slices.front().layer, 8);  // looking towards +y: y = 2 is at the back
  EXPECT_EQ(reversed.slices.back().layer, 0);
}

TEST(AxisSlices, StrideHonoursSlicesAndSampleDistance) {
  // 64 planes, at least 20 slices: stride 3 → 22 planes, centred (63 mod 3 = 0: first plane 0).
  AxisSlicePlan plan = plan_axis_slices({{0, 0, 0}, {63, 1, 1}}, {64, 2, 2}, {1, 0, 0}, 20, 0.0);
  EXPECT_EQ(plan.stride, 3);
  EXPECT_EQ(plan.slices.size(), 22u);
  // Stride 2 on 64 planes: leftover 1 → planes 0, 2, …, 62; the last slab is a full one short.
  plan = plan_axis_slices({{0, 0, 0}, {63, 1, 1}}, {64, 2, 2}, {-1, 0, 0}, 32, 0.0);
  EXPECT_EQ(plan.stride, 2);
  ASSERT_EQ(plan.slices.size(), 32u);
  EXPECT_EQ(plan.slices.front().layer, 0);
  double total = 0.0;
  for (const AxisSlice& s : plan.slices) total += s.thickness_world;
  EXPECT_NEAR(total, 63.0, 1e-12);
  // Sample distance: nearest whole number of voxel spacings.
  plan = plan_axis_slices({{0, 0, 0}, {63, 1, 1}}, {64, 2, 2}, {1, 0, 0}, 1, 3.6);
  EXPECT_EQ(plan.stride, 4);
  EXPECT_DOUBLE_EQ(plan.spacing_world, 4.0);
  EXPECT_EQ(plan.slices.front().layer, 61);  // leftover 63 mod 4 = 3: one plane in, back first
}

TEST(AxisSlices, FlatAxisHasNoSlices) {
  const AxisSlicePlan plan = plan_axis_slices({{0, 0, 0}, {1, 1, 0}}, {8, 8, 1}, {0, 0, -1}, 64, 0.0);
  EXPECT_EQ(plan.axis, 2);
  EXPECT_TRUE(plan.slices.empty());
  EXPECT_TRUE(triangulate_axis_slices({{0, 0, 0}, {1, 1, 0}}, plan).vertices.empty());
}

TEST(AxisSlices, RectanglesLieOnTheirPlanes) {
  const AxisSlicePlan plan = plan_axis_slices(kBox, {9, 9, 9}, {0.9, 0.2, -0.1}, 256, 0.0);
  ASSERT_EQ(plan.axis, 0);
  const std::vector<glm::vec3> tris = triangulate_axis_slices(kBox, plan).vertices;
  ASSERT_EQ(tris.size(), plan.slices.size() * 6);
  for (std::size_t i = 0; i < tris.size(); ++i) {
    EXPECT_FLOAT_EQ(tris[i].x, float(plan.slices[i / 6].position_world));
    EXPECT_GE(tris[i].y, 0.0f);
    EXPECT_LE(tris[i].y, 2.0f);
    EXPECT_GE(tris[i].z, 0.0f);
    EXPECT_LE(tris[i].z, 3.0f);
  }
}

}  // namespace
}  // namespace vkvol::slicing
