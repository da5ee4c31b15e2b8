// Tight proxy geometry: the bounds of the data a transfer function makes visible.
#include <gtest/gtest.h>

#include "slicing/data_bounds.h"

namespace vkvol::slicing {
namespace {

// n³ zeros over [0, n−1]³ (unit spacing, so voxel coordinates are world coordinates).
Volume zeros(int n) { return Volume::create(glm::ivec3(n), VoxelType::Float32).value(); }

// Transparent below `threshold` (as a fraction of [0, 1]), opaque above.
TransferTable step_table(double threshold) {
  TransferTable t;
  t.domain_min = 0.0, t.domain_max = 1.0;
  t.entries.assign(1024, glm::vec4(1.0f, 1.0f, 1.0f, 0.0f));
  for (int i = 0; i < 1024; ++i)
    if (i / 1023.0 >= threshold) t.entries[i].a = 5.0f;
  return t;
}

TEST(DataBounds, CoversABlobAndLittleMore) {
  Volume v = zeros(65);
  for (int k = 40; k <= 44; ++k)
    for (int j = 5; j <= 9; ++j)
      for (int i = 20; i <= 22; ++i) v.set_value(i, j, k, 1.0);
  v.update_range();
  const DataBounds b = tight_data_bounds(compute_brick_ranges(VoxelRows(v)), step_table(0.5));
  ASSERT_TRUE(b.has_data);
  // Every cell touching a set voxel is inside: cells span voxel i−1..i+1 around it.
  EXPECT_LE(b.box.min.x, 19.0);
  EXPECT_GE(b.box.max.x, 23.0);
  EXPECT_LE(b.box.min.y, 4.0);
  EXPECT_GE(b.box.max.y, 10.0);
  EXPECT_LE(b.box.min.z, 39.0);
  EXPECT_GE(b.box.max.z, 45.0);
  // ... and no more than the bricks holding it (16 cells each) plus half a voxel.
  EXPECT_GE(b.box.min.x, 16.0 - 0.5);
  EXPECT_LE(b.box.max.x, 32.0 + 0.5);
  EXPECT_GE(b.box.min.z, 32.0 - 0.5);
  EXPECT_LE(b.box.max.z, 48.0 + 0.5);
  EXPECT_LT(b.visible_bricks, b.total_bricks);
}

TEST(DataBounds, VoxelOnBrickBoundaryMarksBothBricks) {
  Volume v = zeros(49);
  v.set_value(16, 16, 16, 1.0);  // a corner shared by bricks 0 and 1 on every axis
  v.update_range();
  const DataBounds b = tight_data_bounds(compute_brick_ranges(VoxelRows(v)), step_table(0.5));
  ASSERT_TRUE(b.has_data);
  EXPECT_EQ(b.visible_bricks, 8u);
  EXPECT_LE(b.box.min.x, 15.0);
  EXPECT_GE(b.box.max.x, 17.0);
}

TEST(DataBounds, InterpolatedValuesBetweenVoxelsCount) {
  // Voxels are 0 or 1 only, but trilinear samples take every value between: a TF visible only at
  // 0.5 must still keep the cells where 0 meets 1.
  Volume v = zeros(33);
  v.set_value(8, 8, 8, 1.0);
  v.update_range();
  TransferTable t = step_table(2.0);  // nothing visible ...
  t.entries[512].a = 1.0f;            // ... except around 0.5
  const DataBounds b = tight_data_bounds(compute_brick_ranges(VoxelRows(v)), t);
  ASSERT_TRUE(b.has_data);
  EXPECT_LE(b.box.min.x, 7.0);
  EXPECT_GE(b.box.max.x, 9.0);
}

TEST(DataBounds, TransparentEverywhereHasNoData) {
  Volume v = zeros(17);
  v.set_value(3, 3, 3, 1.0);
  v.update_range();
  const DataBounds b = tight_data_bounds(compute_brick_ranges(VoxelRows(v)), step_table(2.0));
  EXPECT_FALSE(b.has_data);
  EXPECT_EQ(b.visible_bricks, 0u);
  EXPECT_DOUBLE_EQ(glm::length(b.box.size()), 0.0);
}

TEST(DataBounds, VisibleZeroKeepsTheWholeBox) {
  Volume v = zeros(40);  // 39 cells: bricks of 16, 16 and 7
  v.set_value(39, 39, 39, 1.0);
  v.update_range();
  const DataBounds b = tight_data_bounds(compute_brick_ranges(VoxelRows(v)), step_table(0.0));
  ASSERT_TRUE(b.has_data);
  EXPECT_EQ(b.visible_bricks, b.total_bricks);
  EXPECT_EQ(b.total_bricks, 27u);
  EXPECT_DOUBLE_EQ(b.box.min.x, 0.0);
  EXPECT_DOUBLE_EQ(b.box.max.z, 39.0);
}

TEST(DataBounds, FlatVolumeKeepsItsDegenerateAxis) {
  Volume v = Volume::create({20, 20, 1}, VoxelType::Float32).value();
  v.set_value(10, 10, 0, 1.0);
  v.update_range();
  const DataBounds b = tight_data_bounds(compute_brick_ranges(VoxelRows(v)), step_table(0.5));
  ASSERT_TRUE(b.has_data);
  EXPECT_DOUBLE_EQ(b.box.min.z, 0.0);
  EXPECT_DOUBLE_EQ(b.box.max.z, 0.0);
  EXPECT_LE(b.box.min.x, 9.0);
  EXPECT_GE(b.box.max.x, 11.0);
}

}  // namespace
}  // namespace vkvol::slicing
