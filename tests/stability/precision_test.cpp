// The same dense scene through 8-bit, 16F and 32F eye buffers: error against the reference must
// order 8 > 16F > 32F, with 32F at the discretisation floor.
#include <gtest/gtest.h>

#include "stability_support.h"
#include "vkvol/volume_io.h"

namespace vkvol::stability {
namespace {

TEST_F(StabilityTest, PrecisionOrders8Then16FThen32F) {
  auto cloud = make_demo_volume("demo:cloud?n=32");
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  const TransferFunction tf = test::normalized_ramp_tf(0.02);
  const Camera camera = Camera::fit(cloud->bounds(), {-0.4, -0.5, -1}, Projection::Perspective, 1.0);
  RenderSettings settings = small_settings(32, 512);
  const Image ref = reference(*cloud, tf, camera, settings, 0.001);
  double err[3];
  const Precision precisions[3] = {Precision::Unorm8, Precision::Float16, Precision::Float32};
  for (int i = 0; i < 3; ++i) {
    settings.precision = precisions[i];
    const Image image = gpu(*cloud, tf, camera, settings);
    expect_sane(image, to_string(precisions[i]), 1e-3);
    err[i] = compare_images(image, ref).relative_rmse;
    VKVOL_MEASURED("demo cloud, 512 slices, precision %-3s: relative RMSE %.3e\n", to_string(precisions[i]), err[i]);
  }
  EXPECT_GT(err[0], err[1]);
  EXPECT_GT(err[1], err[2]);
  EXPECT_LT(err[2], 5e-3);
}

}  // namespace
}  // namespace vkvol::stability
