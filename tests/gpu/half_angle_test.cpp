// Half-angle slicing against the single-scattering CPU reference, and its physical invariants.
#include <gtest/gtest.h>

#include <algorithm>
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

// The light travels at `degrees` from the view direction (0: from behind the camera, 180: into
// the camera), rotating about the y axis.
Light light_at(glm::dvec3 view, double degrees, double intensity = 4.0 * kPi) {
  const double a = glm::radians(degrees);
  const glm::dvec3 v = glm::normalize(view);
  const glm::dvec3 side = glm::normalize(glm::cross(glm::dvec3(0, 1, 0), v));
  Light light;
  light.direction = std::cos(a) * v + std::sin(a) * side;
  light.intensity = intensity;
  return light;
}

class HalfAngle : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    volume_ = test::smooth_blobs(32);
    ASSERT_TRUE(engine().set_volume(volume_).ok());
    settings_.technique = Technique::HalfAngle;
    settings_.width = settings_.height = 48;
    settings_.precision = Precision::Float32;
    settings_.background = {0, 0, 0, 0};
    // A light buffer finer than the image keeps its interpolation error below the slice error.
    settings_.light_buffer_width = settings_.light_buffer_height = 256;
    camera_ = Camera::fit(volume_.bounds(), view_, Projection::Orthographic, 1.0);
  }
  Image render(const Light& light, const TransferFunction& tf) {
    auto image = engine().render(tf, camera_, {&light, 1}, settings_);
    EXPECT_TRUE(image.ok()) << image.error().message;
    if (!image.ok()) return Image(settings_.width, settings_.height);
    EXPECT_TRUE(image->all_finite());
    return std::move(image).value();
  }
  Image reference(const Light& light, const TransferFunction& tf, double step = 0.005, int rays = 192) {
    ReferenceOptions options;
    options.step_world = step;
    options.light_rays = rays;
    auto image = render_reference(volume_, tf, camera_, {&light, 1}, settings_, options);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(settings_.width, settings_.height);
  }

  glm::dvec3 view_{0.0, -0.3, -1.0};
  Volume volume_;
  RenderSettings settings_;
  Camera camera_;
  TransferFunction tf_ = test::ramp_tf(0.3, 0.05);
};

// The reference's own error must be negligible against what it checks: refining its eye step
// and its light grid changes it far less than the GPU bound below.
TEST_F(HalfAngle, ReferenceIsConverged) {
  const Light light = light_at(view_, 60.0);
  const Image coarse = reference(light, tf_);
  const Image fine = reference(light, tf_, 0.0025, 384);
  const double err = compare_images(coarse, fine).relative_rmse;
  std::printf("reference refinement changes the image by %.2e relative RMSE\n", err);
  EXPECT_LT(err, 2e-3);
}

// Relative RMSE falls as slices double, at light angles on both sides of the 90° flip, and is
// below a stated bound at the highest count.
TEST_F(HalfAngle, ConvergesToSingleScatteringAtEveryLightAngle) {
  for (double angle : {0.0, 30.0, 60.0, 89.0, 91.0, 120.0, 150.0, 180.0}) {
    const Light light = light_at(view_, angle);
    const Image ref = reference(light, tf_);
    double previous = 1e9;
    std::printf("light %5.1f deg:", angle);
    for (int slices : {64, 128, 256}) {
      settings_.slices = slices;
      const double err = compare_images(render(light, tf_), ref).relative_rmse;
      std::printf("  %d: %.2e", slices, err);
      EXPECT_LT(err, previous) << "angle " << angle << ", " << slices << " slices";
      previous = err;
    }
    std::printf("\n");
    EXPECT_LT(previous, 1e-3) << "angle " << angle << " at 256 slices";
  }
}

// The slice axis jumps from normalize(l + v) to normalize(l − v) at 90°: both sample the same
// integral, so crossing the flip must change the image no more than turning the light by 1°
// just before or after it does.
TEST_F(HalfAngle, NoPopAtTheNinetyDegreeFlip) {
  settings_.slices = 256;
  const Image a = render(light_at(view_, 88.5), tf_);
  const Image b = render(light_at(view_, 89.5), tf_);
  const Image c = render(light_at(view_, 90.5), tf_);
  const Image d = render(light_at(view_, 91.5), tf_);
  const double before = compare_images(b, a).relative_rmse;
  const double across = compare_images(c, b).relative_rmse;
  const double after = compare_images(d, c).relative_rmse;
  std::printf("88.5->89.5: %.4e, 89.5->90.5 (across the flip): %.4e, 90.5->91.5: %.4e\n", before, across, after);
  // The images change smoothly faster towards grazing light (before < after), so the flip may
  // not exceed the larger of its neighbours: a pop would stand out above both.
  EXPECT_LE(across, std::max(before, after));
  EXPECT_LE(across, 1.05 * before);
}

// Zero extinction everywhere: the image is exactly the background.
TEST_F(HalfAngle, ZeroExtinctionGivesTheBackground) {
  TransferFunction empty;
  empty.points = {{0.0, {1, 1, 1}, 0.0}, {1.0, {1, 1, 1}, 0.0}};
  settings_.background = {0.2, 0.3, 0.4, 1.0};
  settings_.slices = 64;
  const Image image = render(light_at(view_, 30.0), empty);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const glm::vec4 p = image.pixel(x, y);
      ASSERT_FLOAT_EQ(p.r, 0.2f);
      ASSERT_FLOAT_EQ(p.g, 0.3f);
      ASSERT_FLOAT_EQ(p.b, 0.4f);
      ASSERT_FLOAT_EQ(p.a, 1.0f);
    }
}

// Shadows only remove light: every pixel is at most the unshadowed image, which for an
// isotropic phase and a directional light is the emission–absorption image scaled by L/4π.
TEST_F(HalfAngle, NothingExceedsTheUnshadowedImage) {
  settings_.slices = 128;
  const Image lit = render(light_at(view_, 45.0), tf_);
  RenderSettings unlit_settings = settings_;
  unlit_settings.technique = Technique::ViewAligned;
  auto unlit = engine().render(tf_, camera_, unlit_settings);
  ASSERT_TRUE(unlit.ok());
  // The two techniques slice differently; allow their discretisation difference (measured ~1e-4
  // of the peak) but nothing like the light of a missing shadow.
  const float peak = *std::max_element(unlit->rgba.begin(), unlit->rgba.end());
  double darkest_ratio = 1.0;
  for (std::size_t i = 0; i < lit.rgba.size(); i += 4)
    for (int c = 0; c < 3; ++c) {
      EXPECT_LE(lit.rgba[i + c], unlit->rgba[i + c] + 1e-3f * peak);
      if (unlit->rgba[i + c] > 0.05f) darkest_ratio = std::min(darkest_ratio, double(lit.rgba[i + c] / unlit->rgba[i + c]));
    }
  EXPECT_LT(darkest_ratio, 0.7) << "the blobs must shadow each other somewhere";
}

// A fully opaque black layer at the top blocks a light from above: nothing below it is lit.
TEST_F(HalfAngle, BlockedLightContributesNothing) {
  const int n = 24;
  Volume v = Volume::create({n, n, n}, VoxelType::Float32, glm::dvec3(2.0 / (n - 1)), glm::dvec3(-1.0)).value();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) v.set_value(i, j, k, j >= n - 4 ? 1.0 : 0.5);
  v.update_range();
  ASSERT_TRUE(engine().set_volume(v).ok());
  TransferFunction tf;
  tf.reference_length = 0.05;
  tf.points = {{0.5, {1, 1, 1}, 0.3}, {0.9, {1, 1, 1}, 0.3}, {0.9, {0, 0, 0}, 1.0}, {1.0, {0, 0, 0}, 1.0}};
  Light down;
  down.direction = {0.0, -1.0, 0.0};
  down.intensity = 100.0;
  camera_ = Camera::fit(v.bounds(), {0.0, 0.0, -1.0}, Projection::Orthographic, 1.0);
  settings_.slices = 128;
  const Image image = render(down, tf);
  float brightest = 0.0f;
  for (std::size_t i = 0; i < image.rgba.size(); i += 4)
    brightest = std::max({brightest, image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]});
  EXPECT_LT(brightest, 1e-5f);
  ASSERT_TRUE(engine().set_volume(volume_).ok());
}

// Light and eye buffer precision at 64 and 1024 slices: 32F and 16F stay within their bounds
// while 8-bit shows its banding; the ordering is asserted so a precision regression fails.
// Half floats lose faint per-slice increments once the sums grow (docs/MODEL.md): measured on
// lavapipe 0.6% at 64 slices and 6% at 1024, so 16F is for fast previews at high slice counts.
TEST_F(HalfAngle, BufferPrecisionOrdersTheError) {
  const Light light = light_at(view_, 60.0);
  const Image ref = reference(light, tf_);
  const Precision precisions[3] = {Precision::Unorm8, Precision::Float16, Precision::Float32};
  const struct { int slices; double bound_16f, bound_32f; } cases[] = {{64, 1e-2, 2e-3}, {1024, 0.1, 1e-3}};
  for (const auto& c : cases) {
    settings_.slices = c.slices;
    double err[3];
    for (int i = 0; i < 3; ++i) {
      settings_.precision = precisions[i];
      err[i] = compare_images(render(light, tf_), ref).relative_rmse;
      std::printf("%4d slices, precision %-3s: relative RMSE %.3e\n", c.slices, to_string(precisions[i]), err[i]);
    }
    EXPECT_GT(err[0], err[1]) << c.slices << " slices";
    EXPECT_GE(err[1], err[2]) << c.slices << " slices";
    EXPECT_LT(err[1], c.bound_16f) << c.slices << " slices";
    EXPECT_LT(err[2], c.bound_32f) << c.slices << " slices";
  }
}

// An opaque sphere above a thin slab, lit by a slanted directional light, seen from straight
// above: the shadow on the slab is the sphere's projection along the light, an ellipse whose
// half-width across the light's plane is the sphere's radius. Its edge (the half-shadow point)
// must lie where geometry puts it, within one light-buffer texel.
TEST_F(HalfAngle, ShadowEdgeLiesWhereGeometryPutsIt) {
  const int n = 96;
  const double h = 2.0 / (n - 1);
  Volume v = Volume::create({n, n, n}, VoxelType::Float32, glm::dvec3(h), glm::dvec3(-1.0)).value();
  const glm::dvec3 centre(-0.3, 0.3, 0.0);
  const double radius = 0.25, slab_top = -0.4, slab_bottom = -0.5;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 p = glm::dvec3(-1.0) + h * glm::dvec3(i, j, k);
        // Linear ramps across the surfaces so the 0.5 level sits exactly on them.
        const double sphere = std::clamp(0.75 + (radius - glm::length(p - centre)) / (2 * h), 0.0, 1.0);
        const double slab = (p.y <= slab_top && p.y >= slab_bottom) ? 0.5 : 0.0;
        v.set_value(i, j, k, std::max(sphere, slab));
      }
  v.update_range();
  ASSERT_TRUE(engine().set_volume(v).ok());
  TransferFunction tf;  // slab: white, moderately dense; sphere (values above 0.75): opaque
  tf.reference_length = 0.02;
  tf.points = {{0.0, {1, 1, 1}, 0.0}, {0.25, {1, 1, 1}, 0.0}, {0.26, {1, 1, 1}, 0.3},
               {0.74, {1, 1, 1}, 0.3}, {0.75, {1, 1, 1}, 1.0}, {1.0, {1, 1, 1}, 1.0}};
  Light light;
  light.direction = glm::normalize(glm::dvec3(1.0, -1.0, 0.0));
  light.intensity = 4.0 * kPi;
  Camera camera;
  camera.projection = Projection::Orthographic;
  camera.position = {0.0, 3.0, 0.0};
  camera.target = {0.0, 0.0, 0.0};
  camera.up = {0.0, 0.0, -1.0};  // image x = world x, image rows run along world z
  camera.ortho_height = 2.0;
  settings_.width = settings_.height = 200;
  settings_.light_buffer_width = settings_.light_buffer_height = 128;
  settings_.slices = 256;
  auto image = engine().render(tf, camera, {&light, 1}, settings_);
  ASSERT_TRUE(image.ok()) << image.error().message;

  // The shadow's centre on the slab's mid-plane, and the column of pixels through it.
  const double mid = 0.5 * (slab_top + slab_bottom);
  const double shadow_x = centre.x + (centre.y - mid);  // the light drops 1 in y per 1 in x
  const int column = int(std::lround((shadow_x + 1.0) / 2.0 * settings_.width - 0.5));
  auto world_z = [&](int row) { return (row + 0.5) / settings_.height * 2.0 - 1.0; };
  const float lit = image->pixel(column, 5).r, shadowed = image->pixel(column, settings_.height / 2).r;
  ASSERT_GT(lit, 2.0f * shadowed) << "no shadow where geometry puts one";
  const float half = 0.5f * (lit + shadowed);
  double edge = 0.0;  // first crossing of the half level from the centre outwards, interpolated
  for (int row = settings_.height / 2; row < settings_.height - 1; ++row) {
    const float a = image->pixel(column, row).r, b = image->pixel(column, row + 1).r;
    if (a < half && b >= half) {
      edge = world_z(row) + double((half - a) / (b - a)) * (world_z(row + 1) - world_z(row));
      break;
    }
  }
  const double light_texel = 2.0 * 0.5 * v.bounds().diagonal() * 1.01 / settings_.light_buffer_width;
  std::printf("shadow half-width %.4f, geometric %.4f, light texel %.4f\n", edge, radius, light_texel);
  EXPECT_NEAR(edge, radius, light_texel);
  ASSERT_TRUE(engine().set_volume(volume_).ok());
}

}  // namespace
}  // namespace vkvol

namespace vkvol {
namespace {

// Surface shading in half-angle (Kniss's mix (1 − S)·phase + S·Blinn–Phong, S from the gradient
// magnitude): the GPU converges to the reference that shades the same way, and the term changes
// the image.
TEST_F(HalfAngle, SurfaceShadingMatchesTheReference) {
  TransferFunction tf = tf_;
  tf.surface.weight = 0.8;
  tf.surface.gradient_low = 0.2;
  tf.surface.gradient_high = 1.5;
  const Light light = light_at(view_, 50.0);
  const Image ref = reference(light, tf);
  std::printf("[measured] half-angle with surface shading against the reference:");
  std::vector<double> errors;
  for (int slices : {64, 128, 256}) {
    settings_.slices = slices;
    errors.push_back(compare_images(render(light, tf), ref).relative_rmse);
    std::printf("  %d: %.2e", slices, errors.back());
  }
  std::printf("\n");
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[2], 1.5e-3);
  const double shading_changes = compare_images(render(light, tf), render(light, tf_)).relative_rmse;
  std::printf("[measured] surface shading changes the image by %.3f relative RMSE\n", shading_changes);
  EXPECT_GT(shading_changes, 0.05);
}

}  // namespace
}  // namespace vkvol
