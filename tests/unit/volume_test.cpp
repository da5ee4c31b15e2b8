#include <gtest/gtest.h>

#include "vkvol/volume.h"

namespace vkvol {
namespace {

TEST(Volume, BoundsFollowPointSampleConvention) {
  auto v = Volume::create({4, 3, 2}, VoxelType::UInt8, {0.5, 1.0, 2.0}, {1.0, -1.0, 0.0});
  ASSERT_TRUE(v.ok());
  const Box b = v->bounds();
  EXPECT_DOUBLE_EQ(b.min.x, 1.0);
  EXPECT_DOUBLE_EQ(b.max.x, 1.0 + 3 * 0.5);
  EXPECT_DOUBLE_EQ(b.max.y, -1.0 + 2 * 1.0);
  EXPECT_DOUBLE_EQ(b.max.z, 2.0);
}

TEST(Volume, TrilinearSampleInterpolatesAndClamps) {
  auto v = Volume::create({2, 2, 2}, VoxelType::Float32);
  ASSERT_TRUE(v.ok());
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) v->set_value(i, j, k, i + 2 * j + 4 * k);
  EXPECT_DOUBLE_EQ(v->sample_voxel({0.5, 0.5, 0.5}), 3.5);
  EXPECT_DOUBLE_EQ(v->sample_voxel({0.25, 0.0, 0.0}), 0.25);
  EXPECT_DOUBLE_EQ(v->sample_voxel({-3.0, 0.0, 0.0}), 0.0);
  EXPECT_DOUBLE_EQ(v->sample_voxel({9.0, 9.0, 9.0}), 7.0);
  EXPECT_DOUBLE_EQ(v->value_min(), 0.0);
  EXPECT_DOUBLE_EQ(v->value_max(), 7.0);
}

TEST(Volume, RejectsBadDimsAndSpacing) {
  EXPECT_FALSE(Volume::create({0, 4, 4}, VoxelType::UInt8).ok());
  EXPECT_FALSE(Volume::create({4, 4, 4}, VoxelType::UInt8, {1.0, 0.0, 1.0}).ok());
  EXPECT_FALSE(Volume::create({4, 4, 4}, VoxelType::UInt8, {1.0, -1.0, 1.0}).ok());
  EXPECT_FALSE(Volume::create({100000, 100000, 100000}, VoxelType::Float32).ok());
}

}  // namespace
}  // namespace vkvol
