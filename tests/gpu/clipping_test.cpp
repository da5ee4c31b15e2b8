// Crop box and clip planes: clipped material neither shows nor casts shadows in any technique,
// and the GPU matches the CPU reference, which clips its rays and light paths the same way, with
// planes through the box's corners, edges and faces.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/reference.h"

namespace vkvol {
namespace {

using test::GpuTest;

constexpr double kPi = 3.14159265358979323846;

// Two balls on the x axis of [0, 1]³ with compact support (exactly 0 beyond their radius): a
// blocker at x = 0.25 and a receiver at x = 0.7, apart by empty space around x = 0.47.
Volume two_balls(int n, bool with_blocker) {
  const double h = 1.0 / (n - 1);
  Volume v = Volume::create({n, n, n}, VoxelType::Float32, glm::dvec3(h), glm::dvec3(0.0)).value();
  auto ball = [](glm::dvec3 p, glm::dvec3 c, double r) {
    const double q = glm::dot(p - c, p - c) / (r * r);
    return q < 1.0 ? (1.0 - q) * (1.0 - q) : 0.0;
  };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 p = glm::dvec3(i, j, k) * h;
        double value = ball(p, {0.7, 0.5, 0.5}, 0.2);
        if (with_blocker) value += ball(p, {0.25, 0.5, 0.5}, 0.18);
        v.set_value(i, j, k, value);
      }
  return v;
}

// Absolute (not normalised), so removing the blocker does not move the table.
TransferFunction balls_tf(bool translucent) {
  TransferFunction tf = test::ramp_tf(0.6, 0.05);
  tf.normalized = false;
  if (translucent) {
    for (ControlPoint& p : tf.points) p.transport = glm::dvec3(0.4, 0.7, 0.9) * p.alpha;
    tf.indirect.blur_angle_deg = 20.0;
  }
  return tf;
}

class Clipping : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    settings_.width = settings_.height = 48;
    settings_.slices = 128;
    settings_.precision = Precision::Float32;
    settings_.background = {0, 0, 0, 0};
    settings_.light_buffer_width = settings_.light_buffer_height = 128;
    camera_ = Camera::fit({glm::dvec3(0.0), glm::dvec3(1.0)}, {0.0, -0.2, -1.0}, Projection::Orthographic, 1.0);
    // Travelling +x (slightly down and into the picture): the blocker shadows the receiver.
    light_.direction = glm::normalize(glm::dvec3(1.0, -0.2, -0.3));
    light_.intensity = 4.0 * kPi;
  }
  Image render(const Volume& volume, const TransferFunction& tf, const RenderSettings& settings) {
    EXPECT_TRUE(engine().set_volume(volume).ok());
    auto image = engine().render(tf, camera_, {&light_, 1}, settings);
    EXPECT_TRUE(image.ok()) << image.error().message;
    if (!image.ok()) return Image(settings.width, settings.height);
    EXPECT_TRUE(image->all_finite());
    return std::move(image).value();
  }

  RenderSettings settings_;
  Camera camera_;
  Light light_;
};

// Clipping the blocker away equals a volume without it: the receiver is no longer shadowed (the
// light passes lose it too) and the blocker is not seen. Without clipping the two differ, on the
// receiver's side as well, so a clip applied to the eye passes alone would fail.
TEST_F(Clipping, ClippedMaterialNeitherShowsNorCastsShadows) {
  const Volume full = two_balls(40, true), receiver_only = two_balls(40, false);
  for (Technique t : {Technique::ViewAligned, Technique::AxisAligned, Technique::HalfAngle, Technique::Translucent}) {
    const TransferFunction tf = balls_tf(t == Technique::Translucent);
    RenderSettings plain = settings_;
    plain.technique = t;
    RenderSettings clipped = plain;
    clipped.clip_planes = {{{1.0, 0.0, 0.0}, -0.47}};  // keeps x >= 0.47
    RenderSettings cropped = plain;
    cropped.crop = CropBox{{0.47, -1.0, -1.0}, {2.0, 2.0, 2.0}};
    const Image without = render(receiver_only, tf, plain);
    const double clip_error = compare_images(render(full, tf, clipped), without).relative_rmse;
    const double crop_error = compare_images(render(full, tf, cropped), without).relative_rmse;
    // The receiver's half of the picture, unclipped against blocker-free: what shadows change.
    const Image unclipped = render(full, tf, plain);
    Image right_a(settings_.width / 2, settings_.height), right_b(settings_.width / 2, settings_.height);
    for (int y = 0; y < settings_.height; ++y)
      for (int x = 0; x < settings_.width / 2; ++x) {
        right_a.set_pixel(x, y, unclipped.pixel(x + settings_.width / 2, y));
        right_b.set_pixel(x, y, without.pixel(x + settings_.width / 2, y));
      }
    const double shadow = compare_images(right_a, right_b).relative_rmse;
    std::printf("[measured] %-12s clipped vs without the blocker %.2e, cropped %.2e; unclipped differs on the "
                "receiver's side by %.2e\n",
                to_string(t), clip_error, crop_error, shadow);
    EXPECT_LT(clip_error, 1e-5) << to_string(t);
    EXPECT_LT(crop_error, 1e-5) << to_string(t);
    if (is_lit(t)) {
      EXPECT_GT(shadow, 0.02) << to_string(t) << ": the blocker must shadow the receiver";
    }
  }
}

// Planes through the box's centre along a diagonal, through two opposite edges, along a face
// (keeping everything) and touching one corner only, with a crop box reaching outside the
// volume: the GPU matches the reference that clips the same half-spaces, in every technique the
// reference models.
TEST_F(Clipping, GpuMatchesTheReferenceWithPlanesThroughCornersEdgesAndFaces) {
  const Volume volume = test::smooth_blobs(32);  // box [-1, 1]³
  camera_ = Camera::fit(volume.bounds(), {-0.4, -0.5, -1.0}, Projection::Orthographic, 1.0);
  light_.direction = glm::normalize(glm::dvec3(-0.5, -1.0, -0.4));
  settings_.slices = 256;
  settings_.light_buffer_width = settings_.light_buffer_height = 256;
  const std::vector<std::vector<ClipPlane>> cases = {
      {{{1.0, 1.0, 1.0}, 0.0}},                  // the diagonal plane through the centre
      {{{1.0, 1.0, 0.0}, 0.0}},                  // through the edges (1, -1, z) and (-1, 1, z)
      {{{-1.0, 0.0, 0.0}, 1.0}, {{0.0, 0.0, 1.0}, 1.0}},  // along the faces x = 1 and z = -1
      {{{-1.0, -1.0, -1.0}, 3.0}},               // touching the corner (1, 1, 1)
  };
  for (Technique t : {Technique::ViewAligned, Technique::HalfAngle, Technique::Translucent}) {
    const TransferFunction tf = t == Technique::Translucent ? balls_tf(true) : test::ramp_tf(0.3, 0.05);
    for (std::size_t c = 0; c < cases.size(); ++c) {
      RenderSettings s = settings_;
      s.technique = t;
      s.clip_planes = cases[c];
      if (c == 1) s.crop = CropBox{{-0.6, -2.0, -0.5}, {2.0, 0.7, 2.0}};
      ReferenceOptions options;
      options.step_world = 0.005;
      options.light_rays = 192;
      auto ref = render_reference(volume, tf, camera_, {&light_, 1}, s, options);
      ASSERT_TRUE(ref.ok()) << ref.error().message;
      // A plane through dense material ends the ray inside a slab; the shaders count the part of
      // the slab it keeps, so the cut converges as the unclipped frame does (second order until the
      // light buffer's floor): cutting planes (cases 0, 1) must fall by 2x from 128 to 256 slices
      // and all cases reach the unclipped bound.
      std::printf("[measured] %-12s clip case %zu, relative RMSE against the reference:", to_string(t), c);
      std::vector<double> errors;
      for (int slices : c < 2 ? std::vector<int>{128, 256, 512} : std::vector<int>{512}) {
        s.slices = slices;
        errors.push_back(compare_images(render(volume, tf, s), *ref).relative_rmse);
        std::printf("  %d: %.2e", slices, errors.back());
      }
      std::printf("\n");
      if (c < 2) {
        EXPECT_LT(errors[1], 0.5 * errors[0]) << to_string(t) << ", case " << c;
      }
      EXPECT_LT(errors.back(), 2.5e-4) << to_string(t) << ", case " << c;
    }
  }
}

// Nothing left: a crop box outside the volume, or two opposite half-spaces, give the background
// and no NaN.
TEST_F(Clipping, EverythingClippedGivesTheBackground) {
  const Volume volume = test::smooth_blobs(16);
  settings_.background = {0.1, 0.2, 0.3, 1.0};
  camera_ = Camera::fit(volume.bounds(), {-0.4, -0.5, -1.0}, Projection::Perspective, 1.0);
  for (Technique t : all_techniques()) {
    RenderSettings outside = settings_;
    outside.technique = t;
    outside.crop = CropBox{{5.0, 5.0, 5.0}, {6.0, 6.0, 6.0}};
    RenderSettings opposite = settings_;
    opposite.technique = t;
    opposite.clip_planes = {{{0.0, 1.0, 0.0}, -0.1}, {{0.0, -1.0, 0.0}, -0.1}};  // y >= 0.1 and y <= -0.1
    for (const RenderSettings& s : {outside, opposite}) {
      const Image image = render(volume, test::ramp_tf(), s);
      for (int y = 0; y < image.height; y += 7)
        for (int x = 0; x < image.width; x += 7) {
          const glm::vec4 p = image.pixel(x, y);
          EXPECT_NEAR(p.r, 0.1f, 1e-6) << to_string(t);
          EXPECT_NEAR(p.b, 0.3f, 1e-6) << to_string(t);
        }
    }
  }
}

}  // namespace
}  // namespace vkvol
