// The render plan: each pruning rule keeps its term for a scene that needs it and drops it for one
// that does not, and the pruned image is the full model's (EngineTuning::prune off) within 1e-6
// relative.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>

#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

using test::GpuTest;

constexpr double kPi = 3.14159265358979323846;

bool has_buffer(const RenderPlan& plan, const std::string& name) {
  return std::any_of(plan.buffers.begin(), plan.buffers.end(), [&](const PlanBuffer& b) { return b.name == name; });
}

// The wax block from the front, lit from above and in front (as in translucent_test.cpp).
class RenderPlanTest : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    volume_ = make_demo_volume("demo:wax?n=32").value();
    ASSERT_TRUE(engine().set_volume(volume_).ok());
    settings_.technique = Technique::Translucent;
    settings_.width = settings_.height = 40;
    settings_.light_buffer_width = settings_.light_buffer_height = 64;
    settings_.slices = 64;
    settings_.precision = Precision::Float32;
    settings_.background = {0, 0, 0, 0};
    camera_.projection = Projection::Orthographic;
    camera_.position = {0.0, 0.0, 3.0};
    camera_.target = {0.0, 0.0, 0.0};
    camera_.ortho_height = 1.6;
    light_.direction = glm::normalize(glm::dvec3(0.0, -1.0, -0.6));
    light_.intensity = 4.0 * kPi;
  }
  void TearDown() override {
    engine().set_tuning(EngineTuning{});
    GpuTest::TearDown();
  }
  // Transport colour `transport` (unset: 1 − α) and blur angle.
  static TransferFunction wax_tf(std::optional<glm::dvec3> transport, double blur_deg) {
    TransferFunction tf;
    tf.normalized = true;
    tf.reference_length = 0.05;
    tf.points = {{0.0, {1, 1, 1}, 0.0, transport ? std::optional(glm::dvec3(1.0)) : std::nullopt},
                 {0.5, {1, 1, 1}, 0.0, transport ? std::optional(glm::dvec3(1.0)) : std::nullopt},
                 {0.6, {1, 0.9, 0.8}, 0.3, transport},
                 {1.0, {1, 0.9, 0.8}, 0.3, transport}};
    tf.indirect.blur_angle_deg = blur_deg;
    tf.indirect.blur_reference_distance = 0.1;
    return tf;
  }
  RenderPlan plan(const TransferFunction& tf, bool prune = true) {
    EngineTuning tuning;
    tuning.prune = prune;
    engine().set_tuning(tuning);
    auto p = engine().plan(tf, camera_, {&light_, 1}, settings_);
    engine().set_tuning(EngineTuning{});
    EXPECT_TRUE(p.ok()) << p.error().message;
    return p.ok() ? std::move(p).value() : RenderPlan{};
  }
  Image render(const TransferFunction& tf, bool prune, RenderStats* stats = nullptr) {
    EngineTuning tuning;
    tuning.prune = prune;
    engine().set_tuning(tuning);
    auto image = engine().render(tf, camera_, {&light_, 1}, settings_, stats);
    engine().set_tuning(EngineTuning{});
    EXPECT_TRUE(image.ok()) << image.error().message;
    if (!image.ok()) return Image(settings_.width, settings_.height);
    EXPECT_TRUE(image->all_finite());
    return std::move(image).value();
  }
  // Pruned against the full model.
  double pruning_error(const TransferFunction& tf) {
    const Image pruned = render(tf, true), full = render(tf, false);
    return compare_images(pruned, full).relative_rmse;
  }

  Volume volume_;
  RenderSettings settings_;
  Camera camera_;
  Light light_;
};

// Rule (a): indirect light equal to the direct light and no blur → translucency runs as half-angle.
TEST_F(RenderPlanTest, IndirectLightOnlyWhenItDiffersFromDirect) {
  const RenderPlan chromatic = plan(wax_tf(glm::dvec3(0.97, 0.88, 0.72), 0.0));
  EXPECT_TRUE(chromatic.indirect_light);
  EXPECT_EQ(chromatic.technique, Technique::Translucent);
  EXPECT_TRUE(has_buffer(chromatic, "translucency light buffers"));

  const RenderPlan blurred = plan(wax_tf(std::nullopt, 20.0));
  EXPECT_TRUE(blurred.indirect_light);
  EXPECT_EQ(blurred.technique, Technique::Translucent);

  for (const auto& transport : {std::optional<glm::dvec3>{}, std::optional(glm::dvec3(0.7))}) {  // both 1 − α
    const RenderPlan same = plan(wax_tf(transport, 0.0));
    EXPECT_FALSE(same.indirect_light);
    EXPECT_EQ(same.requested, Technique::Translucent);
    EXPECT_EQ(same.technique, Technique::HalfAngle);
    EXPECT_FALSE(has_buffer(same, "translucency light buffers"));
    EXPECT_TRUE(has_buffer(same, "light buffer"));
    EXPECT_LT(same.device_bytes, plan(wax_tf(transport, 0.0), false).device_bytes);
  }
  // Below 32f the half-angle light pass rounds differently from translucency's: the translucent
  // path stays (a dark light switches at any precision).
  settings_.precision = Precision::Float16;
  EXPECT_EQ(plan(wax_tf(std::nullopt, 0.0)).technique, Technique::Translucent);
  EXPECT_FALSE(plan(wax_tf(std::nullopt, 0.0)).indirect_light);
  light_.intensity = 0.0;
  EXPECT_EQ(plan(wax_tf(std::nullopt, 0.0)).technique, Technique::HalfAngle);
  light_.intensity = 4.0 * kPi;
  settings_.precision = Precision::Float32;
  // Unpruned, every term is on.
  EXPECT_TRUE(plan(wax_tf(std::nullopt, 0.0), false).indirect_light);
}

TEST_F(RenderPlanTest, HalfAnglePathEqualsTheTranslucentModel) {
  for (const auto& transport : {std::optional<glm::dvec3>{}, std::optional(glm::dvec3(0.7))}) {
    RenderStats pruned_stats, full_stats;
    const Image pruned = render(wax_tf(transport, 0.0), true, &pruned_stats);
    const Image full = render(wax_tf(transport, 0.0), false, &full_stats);
    EXPECT_EQ(pruned_stats.technique, Technique::HalfAngle);
    EXPECT_EQ(full_stats.technique, Technique::Translucent);
    EXPECT_EQ(pruned_stats.light_passes, plan(wax_tf(transport, 0.0)).light_draws);
    const double err = compare_images(pruned, full).relative_rmse;
    std::printf("indirect = direct, no blur: pruned vs full %.3e\n", err);
    EXPECT_LT(err, 1e-6);
  }
}

// Rule (b): the gradient volume and the S term only when the surface weight is > 0.
TEST_F(RenderPlanTest, SurfaceShadingOnlyWithSurfaceWeight) {
  TransferFunction tf = wax_tf(glm::dvec3(0.97, 0.88, 0.72), 0.0);
  const RenderPlan volume_only = plan(tf);
  EXPECT_FALSE(volume_only.surface_shading);
  EXPECT_FALSE(has_buffer(volume_only, "gradient volume"));
  tf.surface.weight = 0.5;
  const RenderPlan surface = plan(tf);
  EXPECT_TRUE(surface.surface_shading);
  EXPECT_TRUE(has_buffer(surface, "gradient volume"));
  EXPECT_EQ(surface.technique, Technique::Translucent);
  // The half-angle path has no surface term: equal indirect light alone does not switch to it.
  TransferFunction plain = wax_tf(std::nullopt, 0.0);
  plain.surface.weight = 0.5;
  const RenderPlan kept = plan(plain);
  EXPECT_FALSE(kept.indirect_light);
  EXPECT_EQ(kept.technique, Technique::Translucent);
}

TEST_F(RenderPlanTest, NoSurfaceTermEqualsTheFullModel) {
  const double err = pruning_error(wax_tf(glm::dvec3(0.97, 0.88, 0.72), 20.0));
  std::printf("surface weight 0: pruned vs full %.3e\n", err);
  EXPECT_LT(err, 1e-6);
}

// Rule (c): a dark light has no light passes; the eye passes leave only the attenuation.
TEST_F(RenderPlanTest, LightPassesOnlyWhenTheLightCarriesEnergy) {
  TransferFunction tf = wax_tf(glm::dvec3(0.97, 0.88, 0.72), 20.0);
  tf.surface.weight = 0.5;
  for (Technique technique : {Technique::HalfAngle, Technique::Translucent}) {
    settings_.technique = technique;
    const RenderPlan lit = plan(tf);
    EXPECT_TRUE(lit.light_passes);
    EXPECT_GT(lit.light_draws, 0);
    for (const auto& [color, intensity] : {std::pair{glm::dvec3(1.0), 0.0}, std::pair{glm::dvec3(0.0), 5.0}}) {
      light_.color = color;
      light_.intensity = intensity;
      const RenderPlan dark = plan(tf);
      EXPECT_FALSE(dark.light_passes);
      EXPECT_EQ(dark.light_draws, 0);
      EXPECT_EQ(dark.light_passes_per_slice, 0);
      EXPECT_FALSE(dark.surface_shading);
      EXPECT_FALSE(dark.indirect_light);
      EXPECT_EQ(dark.technique, Technique::HalfAngle);
      EXPECT_TRUE(plan(tf, false).light_passes);
    }
    light_ = Light{};
    light_.direction = glm::normalize(glm::dvec3(0.0, -1.0, -0.6));
    light_.intensity = 4.0 * kPi;
  }
}

TEST_F(RenderPlanTest, DarkLightEqualsTheFullModel) {
  TransferFunction tf = wax_tf(glm::dvec3(0.97, 0.88, 0.72), 20.0);
  tf.surface.weight = 0.5;
  light_.intensity = 0.0;
  for (Technique technique : {Technique::HalfAngle, Technique::Translucent}) {
    settings_.technique = technique;
    RenderStats pruned_stats, full_stats;
    const Image pruned = render(tf, true, &pruned_stats), full = render(tf, false, &full_stats);
    EXPECT_EQ(pruned_stats.light_passes, 0);
    EXPECT_GT(full_stats.light_passes, 0);
    EXPECT_EQ(pruned_stats.technique, Technique::HalfAngle);
    EXPECT_EQ(full_stats.technique, technique);
    const double err = compare_images(pruned, full).relative_rmse;
    std::printf("%s, dark light: pruned vs full %.3e\n", to_string(technique), err);
    EXPECT_LT(err, 1e-6);
    float max_rgb = 0.0f, max_alpha = 0.0f;
    for (int y = 0; y < pruned.height; ++y)
      for (int x = 0; x < pruned.width; ++x) {
        const glm::vec4 p = pruned.pixel(x, y);
        max_rgb = std::max({max_rgb, p.r, p.g, p.b});
        max_alpha = std::max(max_alpha, p.a);
      }
    EXPECT_EQ(max_rgb, 0.0f);
    EXPECT_GT(max_alpha, 0.5f) << "the block still attenuates";
  }
}

// The plan reports what the render does: slices, the tight box and the eye buffer's bytes.
TEST_F(RenderPlanTest, PlanMatchesTheRender) {
  settings_.technique = Technique::HalfAngle;
  const TransferFunction tf = wax_tf(std::nullopt, 0.0);
  const RenderPlan p = plan(tf);
  RenderStats stats;
  render(tf, true, &stats);
  EXPECT_EQ(p.slices, stats.slices);
  EXPECT_EQ(p.light_draws, stats.light_passes);
  EXPECT_EQ(p.technique, stats.technique);
  EXPECT_DOUBLE_EQ(p.drawn_box_fraction, stats.drawn_box_fraction);
  EXPECT_LE(p.slices_drawn, p.slices);
  EXPECT_GT(p.slices_drawn, 0);
  EXPECT_EQ(p.eye_draws, p.slices_drawn);
  EXPECT_EQ(p.eye_passes_per_slice, 1);
  EXPECT_EQ(p.light_passes_per_slice, 1);
  const auto eye = std::find_if(p.buffers.begin(), p.buffers.end(), [](const PlanBuffer& b) { return b.name == "eye buffer"; });
  ASSERT_NE(eye, p.buffers.end());
  EXPECT_EQ(eye->bytes, std::uint64_t(40 * 40 * 16));
  std::uint64_t sum = 0;
  for (const PlanBuffer& b : p.buffers) sum += b.bytes;
  EXPECT_EQ(p.device_bytes, sum);
}

TEST_F(RenderPlanTest, LitTechniqueWithoutALightFails) {
  auto p = engine().plan(wax_tf(std::nullopt, 0.0), camera_, {}, settings_);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find("translucent"), std::string::npos) << p.error().message;
}

}  // namespace
}  // namespace vkvol
