// Tight proxy geometry changes no pixel (within float rounding of the clipped polygons), the
// per-pass timestamps add up, and the throughput probe draws what it says.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"
#include "test_volumes.h"

namespace vkvol {
namespace {

using test::GpuTest;

// n³ voxels over [-1, 1]³, zero but for quadratic blobs of `radius` around `centres`.
Volume blobs(int n, std::initializer_list<glm::dvec3> centres, double radius) {
  Volume v = Volume::create(glm::ivec3(n), VoxelType::Float32, glm::dvec3(2.0 / (n - 1)), glm::dvec3(-1.0)).value();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 p = glm::dvec3(i, j, k) / double(n - 1) * 2.0 - 1.0;
        double r = 1.0;
        for (const glm::dvec3& c : centres) r = std::min(r, glm::length(p - c) / radius);
        v.set_value(i, j, k, 1.0 - r * r);
      }
  v.update_range();
  return v;
}

// A blob in one corner of the box: most of the box is empty space.
Volume corner_blob(int n) { return blobs(n, {{0.45, -0.4, 0.35}}, 0.35); }

// Renders with `tuning`, then restores the default tuning.
Result<Image> render_tuned(Engine& engine, const EngineTuning& tuning, const TransferFunction& tf, const Camera& camera,
                           const Light& light, const RenderSettings& s, RenderStats* stats) {
  set_tuning(engine, tuning);
  auto image = engine.render(tf, camera, {&light, 1}, s, stats);
  set_tuning(engine, EngineTuning{});
  return image;
}

double mean_alpha(const Image& image) {
  double alpha = 0.0;
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) alpha += double(image.rgba[i]);
  return alpha / double(image.width * image.height);
}

// Transparent below 0.1 of the range, so the blob's fringe and the zeros outside it are empty.
TransferFunction fringe_tf() {
  TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = 0.05;
  tf.points = {{0.0, {1, 1, 1}, 0.0}, {0.1, {1, 0.8, 0.6}, 0.0}, {0.5, {0.9, 0.9, 1.0}, 0.3}, {1.0, {1, 1, 1}, 0.6}};
  return tf;
}

struct Case {
  Technique technique;
  Projection projection;
  glm::dvec3 light_dir;
};

class TightBounds : public GpuTest, public ::testing::WithParamInterface<Case> {};
class Performance : public GpuTest {};

TEST_P(TightBounds, ImageUnchangedWithin1e6Relative) {
  const Case c = GetParam();
  const Volume volume = corner_blob(48);
  ASSERT_TRUE(engine().set_volume(volume).ok());
  RenderSettings s;
  s.technique = c.technique;
  s.width = s.height = 64;
  s.slices = 96;
  s.precision = Precision::Float32;
  const Camera camera = Camera::fit(volume.bounds(), {-0.4, -0.3, -1.0}, c.projection, 1.0);
  Light light;
  light.direction = c.light_dir;
  light.intensity = 10.0;
  const TransferFunction tf = fringe_tf();

  RenderStats tight_stats, full_stats;
  auto tight = render_tuned(engine(), EngineTuning{.tight_bounds = true}, tf, camera, light, s, &tight_stats);
  auto full = render_tuned(engine(), EngineTuning{.tight_bounds = false}, tf, camera, light, s, &full_stats);
  ASSERT_TRUE(tight.ok()) << tight.error().message;
  ASSERT_TRUE(full.ok()) << full.error().message;

  // The test means something only if clipping removed most of the box and the image has content.
  EXPECT_LT(tight_stats.drawn_box_fraction, 0.4);  // 2 of 3 bricks per axis
  EXPECT_DOUBLE_EQ(full_stats.drawn_box_fraction, 1.0);
  EXPECT_LT(tight_stats.fragments, 0.5 * full_stats.fragments);
  EXPECT_EQ(tight_stats.slices, full_stats.slices) << "the planes do not depend on the data";
  const ImageError e = compare_images(*tight, *full);
  EXPECT_LE(e.relative_rmse, 1e-6);
  EXPECT_GT(mean_alpha(*full), 0.02) << "the blob is visible";
}

INSTANTIATE_TEST_SUITE_P(
    Techniques, TightBounds,
    ::testing::Values(Case{Technique::ViewAligned, Projection::Perspective, {0, -1, 0}},
                      Case{Technique::ViewAligned, Projection::Orthographic, {0, -1, 0}},
                      Case{Technique::HalfAngle, Projection::Perspective, {0.6, -0.7, -0.4}},
                      Case{Technique::HalfAngle, Projection::Orthographic, {-0.3, 0.2, 1.0}}),  // light faces the eye
    [](const ::testing::TestParamInfo<Case>& param_info) {
      const Case& c = param_info.param;
      return std::string(c.technique == Technique::HalfAngle ? "HalfAngle" : "ViewAligned") +
             (c.projection == Projection::Perspective ? "Perspective" : "Orthographic") +
             std::to_string(param_info.index);
    });

// Two blobs in opposite corners: their bounding box is the whole volume, so only brick-level
// skipping can shrink the slices (to the hull of the bricks each plane cuts).
Volume opposite_blobs(int n) { return blobs(n, {glm::dvec3(0.7), glm::dvec3(-0.7)}, 0.3); }

class BrickSkipping : public GpuTest, public ::testing::WithParamInterface<Case> {};

TEST_P(BrickSkipping, ImageUnchangedWithin1e6RelativeAndFewerFragments) {
  const Case c = GetParam();
  const Volume volume = opposite_blobs(97);  // 6 bricks per axis
  ASSERT_TRUE(engine().set_volume(volume).ok());
  RenderSettings s;
  s.technique = c.technique;
  s.width = s.height = 64;
  s.light_buffer_width = s.light_buffer_height = 64;  // the eye's fragments are what bricks narrow
  s.slices = 96;
  s.precision = Precision::Float32;
  const Camera camera = Camera::fit(volume.bounds(), {-0.4, 0.3, -1.0}, c.projection, 1.0);
  Light light;
  light.direction = c.light_dir;
  light.intensity = 10.0;
  TransferFunction tf = fringe_tf();
  if (c.technique == Technique::Translucent) {  // terms that keep the translucent path recording
    tf.indirect.blur_angle_deg = 8.0;
    tf.surface.weight = 0.5;
    tf.surface.gradient_high = 1.0;
  }

  RenderStats bricks_stats, box_stats, full_stats;
  auto bricks = render_tuned(engine(), EngineTuning{.tight_bounds = true, .brick_skipping = true}, tf, camera, light,
                             s, &bricks_stats);
  auto box = render_tuned(engine(), EngineTuning{.tight_bounds = true, .brick_skipping = false}, tf, camera, light, s,
                          &box_stats);
  auto full = render_tuned(engine(), EngineTuning{.tight_bounds = false, .brick_skipping = false}, tf, camera, light,
                           s, &full_stats);
  ASSERT_TRUE(bricks.ok()) << bricks.error().message;
  ASSERT_TRUE(box.ok()) << box.error().message;
  ASSERT_TRUE(full.ok()) << full.error().message;

  EXPECT_GT(box_stats.fragments, 0.9 * full_stats.fragments) << "the blobs' box is the whole volume";
  // Translucency's full-screen light passes (scissored to the data's box) are not narrowed.
  EXPECT_LT(bricks_stats.fragments, (c.technique == Technique::Translucent ? 0.95 : 0.6) * box_stats.fragments);
  std::printf("[measured] %s fragments: bricks %.0f, tight box %.0f, whole box %.0f\n", to_string(c.technique),
              bricks_stats.fragments, box_stats.fragments, full_stats.fragments);
  EXPECT_LE(compare_images(*bricks, *full).relative_rmse, 1e-6);
  EXPECT_LE(compare_images(*box, *full).relative_rmse, 1e-6);
  EXPECT_GT(mean_alpha(*full), 0.02) << "the blobs are visible";
}

INSTANTIATE_TEST_SUITE_P(
    Techniques, BrickSkipping,
    ::testing::Values(Case{Technique::ViewAligned, Projection::Perspective, {0, -1, 0}},
                      Case{Technique::HalfAngle, Projection::Orthographic, {0.6, -0.7, -0.4}},
                      Case{Technique::HalfAngle, Projection::Perspective, {-0.3, 0.2, 1.0}},  // light faces the eye
                      Case{Technique::Translucent, Projection::Perspective, {0.6, -0.7, -0.4}}),
    [](const ::testing::TestParamInfo<Case>& param_info) {
      return std::string(param_info.param.technique == Technique::ViewAligned ? "ViewAligned"
                         : param_info.param.technique == Technique::HalfAngle ? "HalfAngle"
                                                                              : "Translucent") +
             std::to_string(param_info.index);
    });

TEST_F(Performance, TightBoundsFollowTheTransferFunction) {
  const Volume volume = corner_blob(32);
  ASSERT_TRUE(engine().set_volume(volume).ok());
  RenderSettings s;
  s.width = s.height = 32;
  s.slices = 32;
  const Camera camera = Camera::fit(volume.bounds(), {0, 0, -1}, Projection::Orthographic, 1.0);
  RenderStats st;
  ASSERT_TRUE(engine().render(fringe_tf(), camera, s, &st).ok());
  EXPECT_LT(st.drawn_box_fraction, 0.4);
  // Visible at zero: the whole box again, recomputed for the new table.
  TransferFunction everywhere = fringe_tf();
  everywhere.points[0].alpha = everywhere.points[1].alpha = 0.05;
  ASSERT_TRUE(engine().render(everywhere, camera, s, &st).ok());
  EXPECT_DOUBLE_EQ(st.drawn_box_fraction, 1.0);
  // Invisible everywhere: no fragments, a transparent image.
  TransferFunction nothing = fringe_tf();
  for (auto& p : nothing.points) p.alpha = 0.0;
  auto empty = engine().render(nothing, camera, s, &st);
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(st.fragments, 0.0);
}

TEST_F(Performance, PassTimesAddUpToTheFrame) {
  const Volume volume = test::smooth_blobs(24);
  ASSERT_TRUE(engine().set_volume(volume).ok());
  RenderSettings s;
  s.technique = Technique::HalfAngle;
  s.width = s.height = 48;
  s.slices = 24;
  const Camera camera = Camera::fit(volume.bounds(), {0, -0.3, -1}, Projection::Perspective, 1.0);
  const Light light;
  RenderStats st;
  auto image = render_tuned(engine(), EngineTuning{.pass_timing = true}, test::ramp_tf(), camera, light, s, &st);
  ASSERT_TRUE(image.ok()) << image.error().message;
  if (st.gpu_ms <= 0.0) GTEST_SKIP() << "no timestamps on this device";
  EXPECT_GT(st.gpu_eye_ms, 0.0);
  EXPECT_GT(st.gpu_light_ms, 0.0);
  EXPECT_LE(st.gpu_eye_ms + st.gpu_light_ms, st.gpu_ms * 1.0001);
  // Off again: no split reported.
  ASSERT_TRUE(engine().render(test::ramp_tf(), camera, {&light, 1}, s, &st).ok());
  EXPECT_EQ(st.gpu_eye_ms, 0.0);
}

TEST_F(Performance, ThroughputProbeCountsTheSliceArea) {
  const Volume volume = test::smooth_blobs(16);
  ASSERT_TRUE(engine().set_volume(volume).ok());
  RenderSettings s;
  s.width = s.height = 64;
  s.slices = 10;
  // Orthographic, looking down an axis at a box that fills the view's height: every slice is a
  // square covering the full 64×64 image (fit leaves a margin, so somewhat less).
  const Camera camera = Camera::fit(volume.bounds(), {0, 0, -1}, Projection::Orthographic, 1.0);
  for (ProbeShader shader : {ProbeShader::Trivial, ProbeShader::VolumeFetch}) {
    auto st = render_probe(engine(), shader, camera, s);
    ASSERT_TRUE(st.ok()) << st.error().message;
    EXPECT_EQ(st->slices, 10);
    EXPECT_GT(st->fragments, 10 * 0.3 * 64 * 64);
    EXPECT_LE(st->fragments, 10 * 64 * 64 * 1.0001);
  }
}

}  // namespace
}  // namespace vkvol
