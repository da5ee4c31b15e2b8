// Broken contracts of the API abort with a message in every build type, instead of throwing
// (Result::value() of an error used to throw std::bad_variant_access) or touching other memory
// (Volume::set_value out of range).
#include <gtest/gtest.h>

#include "vkvol/image.h"
#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol {
namespace {

TEST(ContractDeathTest, ValueOfAnErrorAbortsWithItsMessage) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const Result<int> failed = Error{ErrorCode::Io, "cannot read head.nrrd", 0};
  EXPECT_DEATH((void)failed.value(), "contract violation: Result::value\\(\\) called on an error: cannot read head.nrrd");
  const Result<int> fine = 3;
  EXPECT_DEATH((void)fine.error(), "Result::error\\(\\) called on a success");
  const Result<void> done;
  EXPECT_DEATH((void)done.error(), "called on a success");
}

TEST(ContractDeathTest, VoxelIndexOutOfRangeAborts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Volume v = Volume::create({4, 3, 2}, VoxelType::UInt8).value();
  v.set_value(3, 2, 1, 7.0);
  EXPECT_EQ(v.value(3, 2, 1), 7.0);
  EXPECT_DEATH(v.set_value(4, 0, 0, 1.0), "voxel \\(4, 0, 0\\) outside dims 4x3x2");
  EXPECT_DEATH((void)v.value(0, -1, 0), "outside dims");
  const Volume empty;
  EXPECT_DEATH((void)empty.value(0, 0, 0), "outside dims 0x0x0");
}

TEST(ContractDeathTest, PixelOutOfRangeAborts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Image image(3, 2);
  EXPECT_DEATH((void)image.pixel(3, 0), "pixel \\(3, 0\\) outside 3x2");
  EXPECT_DEATH(image.set_pixel(0, -1, glm::vec4(0.0f)), "outside 3x2");
  Image inconsistent;
  inconsistent.width = 4;  // sized without its pixels
  EXPECT_DEATH((void)inconsistent.pixel(0, 0), "outside 4x0");
}

}  // namespace
}  // namespace vkvol
