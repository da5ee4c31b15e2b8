// The render plan on the device: the pruned image is the full model's (EngineTuning::prune off)
// within 1e-6 relative, the plan reports what the render does, and each slice set is
// triangulated once per recorded frame. Which term each scene keeps is derive_plan's rule, tested
// without a device in tests/unit/derive_plan_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>

#include "slicing/slice_region.h"
#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

using test::GpuTest;
using test::wax_tf;

constexpr double kPi = 3.14159265358979323846;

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
    set_tuning(engine(), EngineTuning{});
    GpuTest::TearDown();
  }
  RenderPlan plan(const TransferFunction& tf, bool prune = true) {
    EngineTuning tuning;
    tuning.prune = prune;
    set_tuning(engine(), tuning);
    auto p = engine().plan(tf, camera_, {&light_, 1}, settings_);
    set_tuning(engine(), EngineTuning{});
    EXPECT_TRUE(p.ok()) << p.error().message;
    return p.ok() ? std::move(p).value() : RenderPlan{};
  }
  Image render(const TransferFunction& tf, bool prune, RenderStats* stats = nullptr) {
    EngineTuning tuning;
    tuning.prune = prune;
    set_tuning(engine(), tuning);
    auto image = engine().render(tf, camera_, {&light_, 1}, settings_, stats);
    set_tuning(engine(), EngineTuning{});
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

// Each light pass draws only what passes up to it can have changed, and samples the medium only
// over its slice's footprint; the image is the one every pass sampling the light's whole view of
// the box gives, bit for bit, from fewer fragments.
TEST_F(RenderPlanTest, LightPassRectanglesEqualTheWholeRegion) {
  TransferFunction kniss = wax_tf(glm::dvec3(0.97, 0.88, 0.72), 30.0);
  kniss.surface.weight = 0.5;  // every term on, so pruning changes only the pass rectangles
  TransferFunction physical = kniss;
  physical.indirect.model = IndirectModel::Physical;  // its light decays outside the medium too
  for (const TransferFunction& tf : {kniss, physical}) {
    for (const glm::dvec3 direction : {glm::dvec3(0.0, -1.0, -0.6), glm::dvec3(0.7, -0.5, 0.4)}) {
      light_.direction = glm::normalize(direction);
      RenderStats pruned_stats, full_stats;
      const Image pruned = render(tf, true, &pruned_stats), full = render(tf, false, &full_stats);
      const double err = compare_images(pruned, full).relative_rmse;
      std::printf("%s, light (%.1f %.1f %.1f): pass rectangles vs whole region %.3e, fragments %.0f vs %.0f\n",
                  tf.indirect.model == IndirectModel::Physical ? "physical" : "Kniss", direction.x, direction.y,
                  direction.z, err, pruned_stats.fragments, full_stats.fragments);
      EXPECT_EQ(pruned_stats.technique, Technique::Translucent);
      EXPECT_EQ(err, 0.0);
      // The physical model's wider blur spreads over most of the region within a few passes.
      const bool wide_blur = tf.indirect.model == IndirectModel::Physical;
      EXPECT_LT(pruned_stats.fragments, (wide_blur ? 1.0 : 0.95) * full_stats.fragments);
    }
  }
}

TEST_F(RenderPlanTest, NoSurfaceTermEqualsTheFullModel) {
  const double err = pruning_error(wax_tf(glm::dvec3(0.97, 0.88, 0.72), 20.0));
  std::printf("surface weight 0: pruned vs full %.3e\n", err);
  EXPECT_LT(err, 1e-6);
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

// derive_plan triangulates each slice set a frame draws, once, and the technique records those
// triangles: the eye's set, and for lit half-angle the light's grown set too. A replayed frame
// triangulates nothing.
TEST_F(RenderPlanTest, EachSliceSetIsTriangulatedOncePerRecordedFrame) {
  struct Row {
    const char* name;
    Technique technique;
    std::optional<glm::dvec3> transport;  // unset: translucency records as half-angle (32f)
    double intensity;
    int sets;
  };
  const glm::dvec3 chromatic(0.97, 0.88, 0.72);
  const Row rows[] = {{"view-aligned", Technique::ViewAligned, chromatic, 4.0 * kPi, 1},
                      {"axis-aligned", Technique::AxisAligned, chromatic, 4.0 * kPi, 1},
                      {"half-angle", Technique::HalfAngle, chromatic, 4.0 * kPi, 2},
                      {"half-angle, dark light", Technique::HalfAngle, chromatic, 0.0, 1},
                      {"translucent", Technique::Translucent, chromatic, 4.0 * kPi, 1},
                      {"translucent as half-angle", Technique::Translucent, std::nullopt, 4.0 * kPi, 2}};
  for (const Row& row : rows) {
    settings_.technique = row.technique;
    light_.intensity = row.intensity;
    const TransferFunction tf = wax_tf(row.transport, 0.0);
    std::uint64_t before = slicing::slice_sets_triangulated();
    plan(tf);
    EXPECT_EQ(slicing::slice_sets_triangulated() - before, std::uint64_t(row.sets)) << row.name << ": plan";
    for (int frame = 0; frame < 3; ++frame) {
      before = slicing::slice_sets_triangulated();
      RenderStats stats;
      render(tf, true, &stats);
      const std::uint64_t expected = stats.replayed ? 0 : std::uint64_t(row.sets);
      EXPECT_EQ(slicing::slice_sets_triangulated() - before, expected) << row.name << ": frame " << frame;
      EXPECT_EQ(stats.replayed, frame == 2) << row.name << ": the third equal frame replays";
    }
  }
}

TEST_F(RenderPlanTest, LitTechniqueWithoutALightFails) {
  auto p = engine().plan(wax_tf(std::nullopt, 0.0), camera_, {}, settings_);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find("translucent"), std::string::npos) << p.error().message;
}

// Precision::Auto is chosen per device: the plan says which and why, and the image is the one
// rendered with that precision named.
TEST_F(RenderPlanTest, AutoPrecisionIsTheDevicesChoiceAndSaysWhy) {
  const TransferFunction tf = wax_tf(glm::dvec3(0.97, 0.88, 0.72), 20.0);
  settings_.precision = Precision::Auto;
  const RenderPlan automatic = plan(tf);
  const bool cpu = engine().device().type == "cpu";
  EXPECT_EQ(automatic.precision, Precision::Float32);  // translucency: 32f on any device
  const PlanTerm* term = test::plan_term(automatic, "buffer precision");
  ASSERT_NE(term, nullptr);
  EXPECT_EQ(term->reason.rfind("32f, auto: ", 0), 0u) << term->reason;
  if (cpu) {
    EXPECT_NE(term->reason.find("CPU driver"), std::string::npos);
  }
  const Image chosen = render(tf, true);
  settings_.precision = automatic.precision;
  EXPECT_EQ(compare_images(render(tf, true), chosen).max_abs[3], 0.0);
  EXPECT_EQ(compare_images(render(tf, true), chosen).rmse, 0.0);
}

}  // namespace
}  // namespace vkvol
