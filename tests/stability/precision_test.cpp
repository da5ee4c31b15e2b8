// The same dense scene through 8-bit, 16F and 32F eye buffers: error against the reference must
// order 8 > 16F > 32F, with 32F at the discretisation floor.
#include <gtest/gtest.h>

#include <algorithm>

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

namespace vkvol::stability {
namespace {

// Precision auto on every technique: more slices never make the image worse. A fixed 16F buffer
// does (rounding accumulates per slice), which is why auto picks the format from the device and
// the slice count. The light buffer is 4–5 texels per voxel here: at the default (about one per
// voxel) its bilinear bias (~1.5 % on this cloud) is larger than the slice error above 64 slices,
// and the two partly cancel at low counts, so the error rises by ~20 % towards that floor from 128
// to 1024 slices (docs/PERFORMANCE.md, "Error you can trust").
TEST_F(StabilityTest, AutoPrecisionErrorNeverGrowsWithTheSliceCount) {
  auto cloud = make_demo_volume("demo:cloud?n=32");
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  TransferFunction tf = test::normalized_ramp_tf(0.02);
  for (auto& p : tf.points) p.transport = glm::dvec3(1.0 - 0.3 * p.alpha, 1.0 - 0.6 * p.alpha, 1.0 - p.alpha);
  tf.indirect.blur_angle_deg = 20.0;
  tf.indirect.blur_reference_distance = 0.1;
  const Camera camera = Camera::fit(cloud->bounds(), {-0.4, -0.5, -1}, Projection::Perspective, 1.0);
  Light light;
  light.direction = glm::normalize(glm::dvec3(0.5, -0.7, -0.3));
  light.intensity = 4.0 * 3.14159265358979323846;
  for (Technique technique : {Technique::ViewAligned, Technique::HalfAngle, Technique::Translucent}) {
    RenderSettings settings = small_settings(32, 1024, Precision::Auto);
    settings.technique = technique;
    settings.light_buffer_width = settings.light_buffer_height = 256;
    // The eye step is finer than 1024 slices; the light's needs only follow the voxels (1/32):
    // at 1/8 voxel it is 5.6e-5 (half-angle) and 7.9e-5 (translucent) from a light step of 0.001,
    // far below the floors below, and four times faster (the sanitizer pass's longest test).
    ReferenceOptions options;
    options.step_world = 0.001;
    options.light_step_world = 0.004;
    const Image ref = reference(*cloud, tf, camera, settings, options, {&light, 1});
    double previous = 1e30;
    for (int slices : {64, 128, 256, 512, 1024}) {
      settings.slices = slices;
      const Image image = gpu(*cloud, tf, camera, settings, {&light, 1});
      const double err = compare_images(image, ref).relative_rmse;
      VKVOL_MEASURED("%s, precision auto, %4d slices: relative RMSE %.3e\n", to_string(technique), slices, err);
      // 2 % slack where the error flattens at the reference's own step. Floors the error may
      // wander within once the slices are no longer what limits it: translucency's two discrete
      // blurs (five taps per slice, a sampled Gaussian per reference step) leave ~2e-3
      // (Translucent.ConvergesToTheReference); half-angle's 256² light buffer, bilinear, is
      // 1.02e-3 to 1.09e-3 off the reference (whose light grid follows the data) from 256 slices on.
      // A 16F buffer's growth (2.4 % from 256 to 1024 slices) is far above both.
      const double floor = technique == Technique::Translucent ? 2.5e-3 : technique == Technique::HalfAngle ? 1.2e-3 : 0.0;
      EXPECT_LE(err, std::max(previous * 1.02, floor)) << to_string(technique) << " at " << slices << " slices";
      previous = err;
    }
  }
}

}  // namespace
}  // namespace vkvol::stability
