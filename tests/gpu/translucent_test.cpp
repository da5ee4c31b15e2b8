// Translucency (Kniss et al. 2002) against its CPU reference, its reductions to simpler models,
// its energy bound and the wax block's chromatic depth shift.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/reference.h"
#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

using test::GpuTest;

constexpr double kPi = 3.14159265358979323846;

// The wax block seen from the front, lit from straight above.
class Translucent : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    volume_ = make_demo_volume("demo:wax?n=40").value();
    ASSERT_TRUE(engine().set_volume(volume_).ok());
    settings_.technique = Technique::Translucent;
    settings_.width = settings_.height = 48;
    settings_.light_buffer_width = settings_.light_buffer_height = 128;
    settings_.precision = Precision::Float32;
    settings_.background = {0, 0, 0, 0};
    camera_.projection = Projection::Orthographic;
    camera_.position = {0.0, 0.0, 3.0};
    camera_.target = {0.0, 0.0, 0.0};
    camera_.ortho_height = 1.6;
    // From above and in front: a light grazing the face the eye sees would measure nothing but
    // the light buffer's (and the reference's) resolution at the face's sharp edge.
    light_.direction = glm::normalize(glm::dvec3(0.0, -1.0, -0.6));
    light_.intensity = 4.0 * kPi;
    tf_ = wax_tf({0.97, 0.88, 0.72}, 30.0);
  }
  static TransferFunction wax_tf(glm::dvec3 transport, double blur_deg, BlurRule rule = BlurRule::Distance) {
    TransferFunction tf;
    tf.normalized = true;
    tf.reference_length = 0.05;
    tf.points = {{0.0, {1, 1, 1}, 0.0, glm::dvec3(1.0)}, {0.5, {1, 1, 1}, 0.0, glm::dvec3(1.0)},
                 {0.6, {1, 1, 1}, 0.3, transport}, {1.0, {1, 1, 1}, 0.3, transport}};
    tf.indirect.blur_angle_deg = blur_deg;
    tf.indirect.blur_reference_distance = 0.1;
    tf.indirect.rule = rule;
    return tf;
  }
  Image render(const TransferFunction& tf, Technique technique = Technique::Translucent) {
    RenderSettings s = settings_;
    s.technique = technique;
    auto image = engine().render(tf, camera_, {&light_, 1}, s);
    EXPECT_TRUE(image.ok()) << image.error().message;
    if (!image.ok()) return Image(s.width, s.height);
    EXPECT_TRUE(image->all_finite());
    return std::move(image).value();
  }
  Image reference(const TransferFunction& tf, int rays = 160) {
    ReferenceOptions options;
    options.step_world = 0.004;
    options.light_rays = rays;
    auto image = render_reference(volume_, tf, camera_, {&light_, 1}, settings_, options);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(settings_.width, settings_.height);
  }

  Volume volume_;
  RenderSettings settings_;
  Camera camera_;
  Light light_;
  TransferFunction tf_;
};

// The GPU converges to the CPU reference of the same continuous model (smooth blobs: a sharp
// surface would measure mostly the light buffer's resolution at its edge).
TEST_F(Translucent, ConvergesToTheReference) {
  volume_ = test::smooth_blobs(32);
  ASSERT_TRUE(engine().set_volume(volume_).ok());
  camera_ = Camera::fit(volume_.bounds(), {0.0, -0.3, -1.0}, Projection::Orthographic, 1.0);
  settings_.light_buffer_width = settings_.light_buffer_height = 256;
  TransferFunction tf = test::ramp_tf(0.3, 0.05);
  for (auto& p : tf.points) p.transport = glm::dvec3(1.0 - 0.3 * p.alpha, 1.0 - 0.6 * p.alpha, 1.0 - p.alpha);
  tf.indirect.blur_angle_deg = 30.0;
  tf.indirect.blur_reference_distance = 0.2;
  const Image ref = reference(tf, 256);
  double err[3];
  const int counts[3] = {64, 128, 256};
  for (int i = 0; i < 3; ++i) {
    settings_.slices = counts[i];
    err[i] = compare_images(render(tf), ref).relative_rmse;
    std::printf("%d slices: relative RMSE %.3e\n", counts[i], err[i]);
  }
  // Without blur the error keeps halving (6.6e-5 at 256); the two discrete blurs (five taps per
  // slice on the GPU, separable per step in the reference) leave a floor of ~1.3e-3 that more
  // slices do not lower.
  EXPECT_LT(err[1], err[0]);
  EXPECT_LT(err[2], err[0]);
  EXPECT_LT(err[2], 2e-3);
  ASSERT_TRUE(engine().set_volume(make_demo_volume("demo:wax?n=40").value()).ok());
}

// The physical model (diffusion's fluence marched along the light) against its CPU reference.
// Its blur is wide (variance 1/σ_tr per unit distance), and at wide blurs the GPU and the
// reference disagree by a few per cent even in Kniss's model (docs/MODEL.md, known gaps), so the
// bound is that floor, not the narrow-blur test's 2e-3.
TEST_F(Translucent, PhysicalModelConvergesToItsReference) {
  volume_ = test::smooth_blobs(32);
  ASSERT_TRUE(engine().set_volume(volume_).ok());
  camera_ = Camera::fit(volume_.bounds(), {0.0, -0.3, -1.0}, Projection::Orthographic, 1.0);
  settings_.light_buffer_width = settings_.light_buffer_height = 256;
  TransferFunction tf = test::ramp_tf(0.3, 0.05);
  for (auto& p : tf.points) p.color = glm::mix(p.color, glm::dvec3(1.0), 0.8);  // albedo 0.84..1
  tf.indirect.model = IndirectModel::Physical;
  const Image ref = reference(tf, 128);
  double err[2];
  const int counts[2] = {64, 256};
  for (int i = 0; i < 2; ++i) {
    settings_.slices = counts[i];
    err[i] = compare_images(render(tf), ref).relative_rmse;
    std::printf("physical, %d slices: relative RMSE %.3e\n", counts[i], err[i]);
  }
  EXPECT_LT(err[1], err[0]);
  EXPECT_LT(err[1], 2.5e-2);
  // Multiple scattering adds light: brighter than single scattering of the same medium.
  double physical = 0.0, single = 0.0;
  const Image shadows = render(tf, Technique::HalfAngle), diffuse = render(tf);
  for (std::size_t i = 0; i < diffuse.rgba.size(); ++i) physical += double(diffuse.rgba[i]), single += double(shadows.rgba[i]);
  EXPECT_GT(physical, 1.2 * single);
  ASSERT_TRUE(engine().set_volume(make_demo_volume("demo:wax?n=40").value()).ok());
}

// The distance blur law composes exactly over slices: 256 and 1024 slices agree. Kniss's fixed
// per-slice disk spreads twice as far (in standard deviation) at 4× the slices: they disagree.
TEST_F(Translucent, BlurDoesNotDependOnTheSliceCount) {
  auto difference = [&](const TransferFunction& tf) {
    settings_.slices = 256;
    const Image a = render(tf);
    settings_.slices = 1024;
    const Image b = render(tf);
    return compare_images(a, b).relative_rmse;
  };
  const double distance_rule = difference(tf_);
  TransferFunction kniss = wax_tf({0.97, 0.88, 0.72}, 30.0, BlurRule::PerSlice);
  kniss.indirect.blur_reference_distance = 0.05;  // a disk of half a light texel per slice
  const double per_slice_rule = difference(kniss);
  std::printf("256 vs 1024 slices: distance rule %.3e, per-slice rule %.3e\n", distance_rule, per_slice_rule);
  EXPECT_LT(distance_rule, 5e-3);
  EXPECT_GT(per_slice_rule, 3.0 * distance_rule);
}

// τ_i = τ and no blur: the indirect term is the direct one, and the image is half-angle's.
TEST_F(Translucent, ReducesToHalfAngleShadows) {
  TransferFunction tf = wax_tf(glm::dvec3(1.0 - 0.3), 0.0);  // transport = 1 − α: τ_i = τ
  settings_.slices = 128;
  // The render plan would run this scene as half-angle outright; the full model is under test.
  EngineTuning full = tuning(engine());
  full.prune = false;
  set_tuning(engine(), full);
  RenderStats stats;
  auto rendered = engine().render(tf, camera_, {&light_, 1}, settings_, &stats);
  full.prune = true;
  set_tuning(engine(), full);
  ASSERT_TRUE(rendered.ok()) << rendered.error().message;
  EXPECT_EQ(stats.technique, Technique::Translucent);
  const Image translucent = std::move(rendered).value();
  const Image shadows = render(tf, Technique::HalfAngle);
  const double err = compare_images(translucent, shadows).relative_rmse;
  std::printf("translucent (tau_i = tau, no blur) vs half-angle: %.3e\n", err);
  EXPECT_LT(err, 1e-4);
}

// S = 1 everywhere and no attenuation of the indirect light (transport 1): no shadows, every
// sample Blinn–Phong shaded — the reference's shading with full light.
TEST_F(Translucent, ReducesToBlinnPhongShadedSlicing) {
  TransferFunction tf = wax_tf(glm::dvec3(1.0), 0.0);
  tf.surface.weight = 1.0;  // gradient_low = gradient_high = 0: S = 1 wherever |∇f| ≥ 0
  settings_.slices = 256;
  const Image gpu = render(tf);
  const Image ref = reference(tf);
  const double err = compare_images(gpu, ref).relative_rmse;
  std::printf("S = 1, no shadows: relative RMSE against the reference %.3e\n", err);
  EXPECT_LT(err, 2e-2);
  // The surface term is on: the image differs from pure volume scattering.
  TransferFunction volume_only = tf;
  volume_only.surface.weight = 0.0;
  EXPECT_GT(compare_images(gpu, render(volume_only)).relative_rmse, 0.1);
}

// No energy from nowhere: the light buffers never exceed the incident light in any channel.
TEST_F(Translucent, LightNeverExceedsTheIncidentLight) {
  settings_.slices = 256;
  render(wax_tf({0.97, 0.88, 0.72}, 60.0));
  auto light = read_light_buffer(engine());
  ASSERT_TRUE(light.ok()) << light.error().message;
  float lowest = 1.0f;
  for (float v : light->rgba) {
    ASSERT_LE(v, 1.0f);
    ASSERT_GE(v, 0.0f);
    lowest = std::min(lowest, v);
  }
  EXPECT_LT(lowest, 0.5f) << "the block must attenuate the light somewhere";
}

// The wax block of the paper: light reaches deeper than with direct attenuation alone, and the
// hue shifts from white towards orange with depth (blue is carried least), measured down a
// column of the front face.
TEST_F(Translucent, WaxBlockShiftsHueWithDepth) {
  settings_.slices = 256;
  light_.direction = {0.0, -1.0, 0.0};  // from straight above: depth below the top face is depth along the light
  const Image wax = render(tf_);
  const Image shadows = render(tf_, Technique::HalfAngle);
  // Rows from the top face (y = 0.35) down to the bottom (y = −0.35) in the middle column.
  auto row_of = [&](double y) { return int((0.8 - y) / 1.6 * settings_.height); };
  const int column = settings_.width / 2;
  const glm::vec4 top = wax.pixel(column, row_of(0.28));
  const glm::vec4 mid = wax.pixel(column, row_of(0.0));
  const glm::vec4 deep = wax.pixel(column, row_of(-0.25));
  std::printf("top (%.3f %.3f %.3f), middle (%.3f %.3f %.3f), deep (%.3f %.3f %.3f); shadows-only middle %.3f\n",
              double(top.r), double(top.g), double(top.b), double(mid.r), double(mid.g), double(mid.b), double(deep.r),
              double(deep.g), double(deep.b), double(shadows.pixel(column, row_of(0.0)).r));
  EXPECT_GT(mid.r, 3.0f * shadows.pixel(column, row_of(0.0)).r) << "light must penetrate deeper";
  EXPECT_GT(top.b / top.r, mid.b / mid.r);
  EXPECT_GT(mid.b / mid.r, deep.b / deep.r);
  EXPECT_GT(mid.r, mid.g);
  EXPECT_GT(mid.g, mid.b);
  EXPECT_GT(top.r, mid.r);
  EXPECT_GT(mid.r, deep.r);
}

}  // namespace
}  // namespace vkvol
