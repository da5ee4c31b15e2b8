#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "vkvol/image.h"

namespace vkvol {
namespace {

Image filled(int w, int h, glm::vec4 v) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.set_pixel(x, y, v);
  return img;
}

TEST(Image, PixelRoundTripAndLayout) {
  Image img(3, 2);
  img.set_pixel(2, 1, {0.1f, 0.2f, 0.3f, 0.4f});
  EXPECT_EQ(img.pixel(2, 1), glm::vec4(0.1f, 0.2f, 0.3f, 0.4f));
  EXPECT_EQ(img.rgba[(1 * 3 + 2) * 4 + 3], 0.4f);  // row-major RGBA, row 0 first
  EXPECT_EQ(img.pixel(0, 0), glm::vec4(0.0f));
}

TEST(Image, AllFiniteCatchesNanAndInf) {
  Image img = filled(4, 4, glm::vec4(0.5f));
  EXPECT_TRUE(img.all_finite());
  img.rgba[17] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(img.all_finite());
  img.rgba[17] = 0.0f;
  img.rgba[63] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(img.all_finite());
  EXPECT_TRUE(Image().all_finite());
}

TEST(Image, CompareIdenticalCapsPsnr) {
  const Image a = filled(8, 8, {0.2f, 0.4f, 0.6f, 1.0f});
  const ImageError e = compare_images(a, a);
  EXPECT_EQ(e.rmse, 0.0);
  EXPECT_EQ(e.relative_rmse, 0.0);
  EXPECT_EQ(e.psnr_db, 999.0);  // finite, never +inf
  for (double m : e.max_abs) EXPECT_EQ(m, 0.0);
}

TEST(Image, CompareKnownDifference) {
  // Reference: 0.5 in all 4 channels of 4 pixels (rms 0.5). Test: one red value off by 0.25.
  const Image ref = filled(2, 2, glm::vec4(0.5f));
  Image test = ref;
  test.set_pixel(1, 0, {0.75f, 0.5f, 0.5f, 0.5f});
  const ImageError e = compare_images(test, ref);
  const double rmse = std::sqrt(0.25 * 0.25 / 16.0);
  EXPECT_NEAR(e.rmse, rmse, 1e-15);
  EXPECT_NEAR(e.relative_rmse, rmse / 0.5, 1e-15);
  EXPECT_NEAR(e.psnr_db, 20.0 * std::log10(1.0 / rmse), 1e-12);  // peak max(1, 0.5) = 1
  EXPECT_EQ(e.max_abs[0], 0.25);
  EXPECT_EQ(e.max_abs[1], 0.0);
  EXPECT_EQ(e.max_abs[3], 0.0);
}

TEST(Image, ComparePeakAboveOneAndZeroReference) {
  const Image ref = filled(2, 2, glm::vec4(4.0f));
  const Image test = filled(2, 2, glm::vec4(3.0f));
  const ImageError e = compare_images(test, ref);
  EXPECT_NEAR(e.rmse, 1.0, 1e-15);
  EXPECT_NEAR(e.psnr_db, 20.0 * std::log10(4.0), 1e-12);  // HDR peak 4
  // An all-zero reference: relative error falls back to the absolute one.
  const ImageError z = compare_images(test, filled(2, 2, glm::vec4(0.0f)));
  EXPECT_NEAR(z.relative_rmse, 3.0, 1e-15);
  EXPECT_NEAR(z.rmse, 3.0, 1e-15);
}

TEST(Image, CompareNanIsInfiniteError) {
  const Image ref = filled(2, 2, glm::vec4(0.5f));
  Image test = ref;
  test.rgba[6] = std::numeric_limits<float>::quiet_NaN();
  const ImageError e = compare_images(test, ref);
  EXPECT_TRUE(std::isinf(e.rmse));
  EXPECT_TRUE(std::isinf(e.max_abs[2]));
  EXPECT_TRUE(std::isfinite(e.psnr_db));
  EXPECT_LT(e.psnr_db, 0.0);
}

}  // namespace
}  // namespace vkvol
