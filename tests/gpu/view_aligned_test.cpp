// View-aligned slicing against the double-precision CPU reference and analytic answers.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/reference.h"

namespace vkvol {
namespace {

using test::GpuTest;

class ViewAligned : public GpuTest {
 protected:
  Image render(const Volume& volume, const TransferFunction& tf, const Camera& camera, const RenderSettings& settings) {
    auto uploaded = engine().set_volume(volume);
    EXPECT_TRUE(uploaded.ok()) << uploaded.error().message;
    auto image = engine().render(tf, camera, settings);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(settings.width, settings.height);
  }
  static Image reference(const Volume& volume, const TransferFunction& tf, const Camera& camera,
                         const RenderSettings& settings, double step) {
    ReferenceOptions options;
    options.step_world = step;
    auto image = render_reference(volume, tf, camera, settings, options);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(settings.width, settings.height);
  }
};

// A constant slab seen along its axis: every covered pixel has α = 1 − (1 − α0)^(L/Δ0).
TEST_F(ViewAligned, ConstantSlabMatchesAnalyticOpacity) {
  const Volume volume = test::constant_volume({8, 8, 8}, 0.5, glm::dvec3(1.0 / 7.0));  // unit cube
  TransferFunction tf;
  tf.reference_length = 0.25;
  tf.points = {{0.0, {0.8, 0.4, 0.2}, 0.3}, {1.0, {0.8, 0.4, 0.2}, 0.3}};
  Camera camera;
  camera.projection = Projection::Orthographic;
  camera.position = {0.5, 0.5, 3.0};
  camera.target = {0.5, 0.5, 0.5};
  camera.ortho_height = 2.0;
  RenderSettings settings;
  settings.width = settings.height = 32;
  settings.slices = 64;
  settings.background = {0, 0, 0, 0};
  settings.precision = Precision::Float32;
  const Image image = render(volume, tf, camera, settings);
  const double alpha = 1.0 - std::pow(1.0 - 0.3, 1.0 / 0.25);
  const glm::vec4 centre = image.pixel(16, 16);
  EXPECT_NEAR(centre.a, alpha, 1e-5);
  EXPECT_NEAR(centre.r, 0.8 * alpha, 1e-5);
  EXPECT_NEAR(centre.b, 0.2 * alpha, 1e-5);
  // Outside the cube's footprint (ortho height 2 around x = 0.5: the left quarter is empty).
  EXPECT_EQ(image.pixel(2, 16).a, 0.0f);
}

// The GPU image converges to the reference as slices are added, under perspective.
TEST_F(ViewAligned, ConvergesToReferenceAsSlicesGrow) {
  const Volume volume = test::smooth_blobs(32);
  const TransferFunction tf = test::ramp_tf(0.3, 0.05);
  RenderSettings settings;
  settings.width = settings.height = 64;
  settings.precision = Precision::Float32;
  const Camera camera = Camera::fit(volume.bounds(), {-0.4, -0.5, -1.0}, Projection::Perspective, 1.0);
  const Image ref = reference(volume, tf, camera, settings, 0.002);
  ASSERT_TRUE(ref.all_finite());
  double previous = 1e9;
  for (int slices : {32, 128, 512}) {
    settings.slices = slices;
    const Image image = render(volume, tf, camera, settings);
    ASSERT_TRUE(image.all_finite());
    const double err = compare_images(image, ref).relative_rmse;
    std::printf("slices %4d: relative RMSE %.3e\n", slices, err);
    EXPECT_LT(err, previous) << "error must fall as the slice count grows";
    previous = err;
  }
  EXPECT_LT(previous, 0.01) << "relative RMSE at 512 slices";
}


// Every voxel type goes through its own texture format and value map; all must agree with the
// reference of the same data.
TEST_F(ViewAligned, EveryVoxelTypeMatchesItsReference) {
  const TransferFunction tf = test::ramp_tf(0.3, 0.05);
  RenderSettings settings;
  settings.width = settings.height = 48;
  settings.slices = 256;
  settings.precision = Precision::Float32;
  for (VoxelType type : {VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int16, VoxelType::Float32}) {
    Volume volume = test::smooth_blobs(24, type);
    if (type == VoxelType::Int16) {  // shift into the negative half so the offset map is exercised
      for (int k = 0; k < 24; ++k)
        for (int j = 0; j < 24; ++j)
          for (int i = 0; i < 24; ++i) volume.set_value(i, j, k, volume.value(i, j, k) / 2 - 30000);
      volume.update_range();
    }
    const Camera camera = Camera::fit(volume.bounds(), {0.3, -0.2, -1.0}, Projection::Orthographic, 1.0);
    const Image ref = reference(volume, tf, camera, settings, 0.004);
    const Image image = render(volume, tf, camera, settings);
    const double err = compare_images(image, ref).relative_rmse;
    EXPECT_LT(err, 2e-3) << to_string(type);
  }
}

// A perspective camera inside the volume: slices behind the eye and before the near plane are
// clipped, and the image still matches the reference.
TEST_F(ViewAligned, CameraInsideTheVolumeMatchesReference) {
  const Volume volume = test::smooth_blobs(32);
  const TransferFunction tf = test::ramp_tf(0.3, 0.05);
  Camera camera;
  camera.position = {0.05, -0.1, 0.6};
  camera.target = {0.0, 0.0, -1.0};
  camera.fov_y_deg = 70.0;
  RenderSettings settings;
  settings.width = settings.height = 48;
  settings.slices = 512;
  settings.precision = Precision::Float32;
  const Image ref = reference(volume, tf, camera, settings, 0.002);
  const Image image = render(volume, tf, camera, settings);
  ASSERT_TRUE(image.all_finite());
  EXPECT_GT(ref.pixel(24, 24).a, 0.05f) << "the view must see some of the volume";
  EXPECT_LT(compare_images(image, ref).relative_rmse, 5e-3);
}

// Eye-buffer precision: 32F is closest to the reference, 8-bit furthest; a regression in any
// format breaks the ordering. Blending thousands of faint slices in half floats stalls once a
// slice adds less than half an ulp of the sum, so 16F has an error floor that grows with the
// slice count (measured on lavapipe: ~0.5% at 256 slices, ~2% at 1024).
TEST_F(ViewAligned, BufferPrecisionOrdersTheError) {
  const Volume volume = test::smooth_blobs(32);
  const TransferFunction tf = test::ramp_tf(0.1, 0.05);
  RenderSettings settings;
  settings.width = settings.height = 48;
  const Camera camera = Camera::fit(volume.bounds(), {0.2, 0.1, -1.0}, Projection::Perspective, 1.0);
  const Image ref = reference(volume, tf, camera, settings, 0.001);
  const Precision precisions[3] = {Precision::Unorm8, Precision::Float16, Precision::Float32};
  const struct { int slices; double bound_16f, bound_32f; } cases[] = {{256, 1e-2, 5e-4}, {1024, 3e-2, 1e-4}};
  for (const auto& c : cases) {
    settings.slices = c.slices;
    double err[3];
    for (int i = 0; i < 3; ++i) {
      settings.precision = precisions[i];
      err[i] = compare_images(render(volume, tf, camera, settings), ref).relative_rmse;
      std::printf("%4d slices, precision %-3s: relative RMSE %.3e\n", c.slices, to_string(precisions[i]), err[i]);
    }
    EXPECT_GT(err[0], err[1]) << c.slices << " slices";
    EXPECT_GT(err[1], err[2]) << c.slices << " slices";
    EXPECT_LT(err[1], c.bound_16f) << c.slices << " slices";
    EXPECT_LT(err[2], c.bound_32f) << c.slices << " slices";
  }
}

// A transparent background leaves alpha = coverage, and pixels that miss the box stay exactly
// the (premultiplied) background.
TEST_F(ViewAligned, BackgroundIsCompositedExactly) {
  const Volume volume = test::smooth_blobs(16);
  RenderSettings settings;
  settings.width = settings.height = 32;
  settings.slices = 64;
  settings.precision = Precision::Float32;
  settings.background = {0.25, 0.5, 0.75, 0.5};
  Camera camera = Camera::fit(volume.bounds(), {0, 0, -1}, Projection::Orthographic, 1.0);
  camera.ortho_height *= 3.0;  // leave a wide empty border
  const Image image = render(volume, test::ramp_tf(), camera, settings);
  const glm::vec4 corner = image.pixel(0, 0);
  EXPECT_FLOAT_EQ(corner.r, 0.125f);
  EXPECT_FLOAT_EQ(corner.g, 0.25f);
  EXPECT_FLOAT_EQ(corner.b, 0.375f);
  EXPECT_FLOAT_EQ(corner.a, 0.5f);
}

// Thousands of nearly transparent slices must neither vanish to rounding nor produce NaN.
TEST_F(ViewAligned, NearlyTransparent4096SlicesStayAccurate) {
  const Volume volume = test::smooth_blobs(24);
  const TransferFunction tf = test::ramp_tf(1e-4, 0.05);
  RenderSettings settings;
  settings.width = settings.height = 32;
  settings.slices = 4096;
  settings.precision = Precision::Float32;
  const Camera camera = Camera::fit(volume.bounds(), {0.1, 0.2, -1.0}, Projection::Orthographic, 1.0);
  const Image ref = reference(volume, tf, camera, settings, 0.002);
  const Image image = render(volume, tf, camera, settings);
  ASSERT_TRUE(image.all_finite());
  EXPECT_GT(ref.pixel(16, 16).a, 1e-4f);
  EXPECT_LT(compare_images(image, ref).relative_rmse, 1e-3);
}

}  // namespace
}  // namespace vkvol
