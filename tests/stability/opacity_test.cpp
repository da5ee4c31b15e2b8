// Opacity extremes: faint material over thousands of slices, saturating material, and an
// extinction range of twelve decades in one volume.
#include <gtest/gtest.h>

#include <cmath>

#include "stability_support.h"

namespace vkvol::stability {
namespace {

// A constant unit slab seen along its axis, α0 = 1e-6 per unit length: the exact coverage is
// 1 − (1 − α0)^1 = 1e-6. With 4096 and 16384 slices each slice adds ~1e-10, far below a float's
// ulp of the sum; the Taylor form of 1 − exp(−x) and 32F blending must keep the relative error
// under 1e-3 with no floor (the error at 16384 slices is not worse than at 4096 beyond 2×).
TEST_F(StabilityTest, AlphaNearZero4096Slices) {
  const Volume cube = unit_cube(8);
  const TransferFunction tf = uniform_tf(1e-6, 1.0, {1, 1, 1});
  const Camera camera = ortho_view(cube.bounds(), {0, 0, -1});
  const double exact = correct_opacity(1e-6, 1.0, 1.0);
  double err_at[2] = {0, 0};
  int i = 0;
  for (int slices : {4096, 16384}) {
    RenderSettings settings = small_settings(16, slices);
    const Image image = gpu(cube, tf, camera, settings);
    expect_sane(image, "alpha 1e-6");
    const double a = image.pixel(8, 8).a;
    err_at[i++] = std::abs(a - exact) / exact;
    VKVOL_MEASURED("alpha 1e-6, %5d slices, 32F: coverage %.6e, relative error %.2e (bound 1e-3)\n", slices, a,
                   err_at[i - 1]);
    EXPECT_LT(err_at[i - 1], 1e-3) << slices << " slices";
  }
  // 32F blending itself rounds each of N adds by up to half an ulp of the sum, a floor of about
  // N·2^-24 (1e-3 at 16384); the measured error must stay far below it, not at it.
  EXPECT_LT(err_at[1], 0.25 * 16384 * std::ldexp(1.0, -24)) << "faint slices are being rounded away";
}

// Faint material through a smooth volume, 4096 slices: converges to the reference.
TEST_F(StabilityTest, AlphaNearZeroConvergesToReference) {
  const Volume volume = test::smooth_blobs(24);
  const TransferFunction tf = test::ramp_tf(1e-5, 0.05);
  const Camera camera = Camera::fit(volume.bounds(), {0.2, -0.3, -1}, Projection::Perspective, 1.0);
  RenderSettings settings = small_settings(24, 4096);
  const Image ref = reference(volume, tf, camera, settings, 0.002);
  const Image image = gpu(volume, tf, camera, settings);
  expect_sane(image, "ramp 1e-5");
  const double err = compare_images(image, ref).relative_rmse;
  VKVOL_MEASURED("ramp alpha 1e-5, 4096 slices, 32F: relative RMSE %.3e (bound 2e-3)\n", err);
  EXPECT_LT(err, 2e-3);
}

// α0 = 1 − 1e-7 and α0 = 1 (capped at optical depth 69) over 4096 slices in every precision:
// the covered centre saturates to 1 and nothing overshoots it, nor does colour exceed alpha.
TEST_F(StabilityTest, AlphaNearOne4096Slices) {
  const Volume cube = unit_cube(8);
  for (double alpha : {1.0 - 1e-7, 1.0}) {
    for (Precision p : {Precision::Unorm8, Precision::Float16, Precision::Float32}) {
      const TransferFunction tf = uniform_tf(alpha, 0.01, {1, 1, 1});
      const Camera camera = Camera::fit(cube.bounds(), {0.3, 0.2, -1}, Projection::Perspective, 1.0);
      RenderSettings settings = small_settings(16, 4096, p);
      // The blend's own saturation: early termination would stop the pixel at alpha 0.999.
      settings.termination_opacity = 1.0;
      const Image image = gpu(cube, tf, camera, settings);
      const std::string what = std::string(alpha < 1.0 ? "alpha 1-1e-7 " : "alpha 1 ") + to_string(p);
      // No overshoot in any format. Saturation reaches 1 up to the buffer's rounding: blending
      // dst = src + (1 − a)·dst stalls once (1 − a)·(1 − dst) is below half an ulp, one 8-bit
      // step (1/255) or two half-float ulps (2^-10) short of 1 at worst.
      expect_sane(image, what, 1e-7);
      const double bound = p == Precision::Unorm8 ? 1.0 / 255 + 1e-6 : p == Precision::Float16 ? 0x1p-10 : 1e-6;
      const double centre = image.pixel(8, 8).a;
      VKVOL_MEASURED("%s: centre alpha %.9f, max alpha %.9f (bound: <= 1, >= 1 - %.2e)\n", what.c_str(), centre,
                     max_alpha(image), bound);
      EXPECT_NEAR(centre, 1.0, bound) << what;
      // Terminated, the pixel stops at or above the threshold and still never overshoots.
      settings.termination_opacity = 0.999;
      const Image stopped = gpu(cube, tf, camera, settings);
      expect_sane(stopped, what + " terminated", 1e-7);
      EXPECT_GE(stopped.pixel(8, 8).a, 0.999 - bound) << what;
    }
  }
}

// Extinction from 1e-6 to 1e6 per world unit in one volume: values along x map through a
// log-spaced transfer function, so thin and dense material sit side by side. The GPU must match
// the reference (both sample the same table) and stay finite.
TEST_F(StabilityTest, ExtinctionSpanning1em6To1e6) {
  const int n = 32;
  Volume volume = Volume::create({n, n, n}, VoxelType::Float32, glm::dvec3(1.0 / (n - 1))).value();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) volume.set_value(i, j, k, double(i) / (n - 1));
  volume.update_range();
  // σ = −ln(1 − α0)/Δ0, so α0 = −expm1(−σΔ0); Δ0 small enough that σ = 1e6 is below the cap.
  TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = 1e-5;
  for (int e = -6; e <= 6; ++e) {
    const double sigma = std::pow(10.0, e);
    tf.points.push_back({double(e + 6) / 12.0, {0.9, 0.6, 0.3}, -std::expm1(-sigma * tf.reference_length)});
  }
  ASSERT_TRUE(tf.validate().ok());
  const TransferTable table = tf.bake(0.0, 1.0);
  EXPECT_NEAR(table.entries.front().a, 1e-6, 1e-10);
  EXPECT_NEAR(table.entries.back().a, 1e6, 1.0);

  Camera camera = ortho_view(volume.bounds(), {0, 0.1, -1});
  camera.ortho_height = 1.05;  // the box fills the frame: pixel 1 is thin, pixel 30 dense
  RenderSettings settings = small_settings(32, 1024);
  const Image image = gpu(volume, tf, camera, settings);
  expect_sane(image, "extinction 1e-6..1e6");
  const Image ref = reference(volume, tf, camera, settings, 0.0005);
  const ImageError e = compare_images(image, ref);
  VKVOL_MEASURED("extinction 1e-6..1e6, 1024 slices, 32F: relative RMSE %.3e, max |d alpha| %.2e (bound 1e-2)\n",
                 e.relative_rmse, e.max_abs[3]);
  EXPECT_LT(e.relative_rmse, 1e-2);
  // The thin end (left) is nearly clear, the dense end (right) opaque.
  EXPECT_LT(image.pixel(1, 16).a, 1e-3);
  EXPECT_GT(image.pixel(30, 16).a, 0.999);
}

}  // namespace
}  // namespace vkvol::stability
