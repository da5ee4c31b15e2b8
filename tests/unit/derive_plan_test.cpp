// derive_plan without a device: the volume enters as plain data, so every rule of the frame plan
// is checked here on the CPU: each pruning term on exactly where the scene needs it, the path
// translucency records on, the termination rules, and a report derived from the plan's own
// geometry and resource list. The GPU tests (render_plan_test.cpp, early_termination_test.cpp)
// check that a render does what these plans say.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "plan/frame_plan.h"
#include "slicing/data_bounds.h"
#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

using test::plan_has_buffer;
using test::plan_term;
using test::wax_tf;

constexpr double kPi = 3.14159265358979323846;

// A scene and the engine's tuning, turned into PlanInputs the way Engine::plan does (the volume's
// bricks, tight bounds and coarse copy on the CPU), with a device that has a stencil format.
struct PlanScene {
  Volume volume;
  TransferFunction tf;
  Camera camera;
  std::vector<Light> lights;
  RenderSettings settings;
  bool prune = true, tight_bounds = true, brick_skipping = true;
  bool early_termination = true, force_early_termination = false, estimate = true;
  std::optional<plan::TexelFormat> termination_mask = plan::TexelFormat::D24UnormS8Uint;

  Result<plan::FramePlan> derive() const {
    const TransferTable table = tf.bake(volume.value_min(), volume.value_max());
    const CameraMatrices matrices =
        camera_matrices(camera, volume.bounds(), double(settings.width) / double(settings.height));
    const slicing::BrickRanges bricks = slicing::compute_brick_ranges(VoxelRows(volume));
    const slicing::DataBounds bounds = slicing::tight_data_bounds(bricks, table);
    slicing::SliceRegion region = volume.bounds();
    if (tight_bounds) {
      region = bounds.box;
      if (brick_skipping && bounds.has_data) region = {bounds.box, bounds.hull_bricks, bounds.brick_size_world};
    }
    const plan::CoarseVolume coarse = plan::CoarseVolume::average(VoxelRows(volume));
    return plan::derive_plan({tf, table, lights, settings, camera, matrices, plan::describe(volume), region,
                              tight_bounds ? &bounds : nullptr, brick_skipping, prune, early_termination,
                              termination_mask, estimate ? &coarse : nullptr, force_early_termination});
  }
  plan::FramePlan plan() const {
    auto p = derive();
    EXPECT_TRUE(p.ok()) << p.error().message;
    return p.ok() ? std::move(p).value() : plan::FramePlan{};
  }
};

int nonempty_slices(const slicing::SliceTriangles& triangles) {
  return int(std::count_if(triangles.count.begin(), triangles.count.end(), [](std::uint32_t c) { return c > 0; }));
}

// The wax block from the front, lit from above and in front (render_plan_test.cpp's scene).
class DerivePlan : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_.volume = make_demo_volume("demo:wax?n=32").value();
    scene_.settings.technique = Technique::Translucent;
    scene_.settings.width = scene_.settings.height = 40;
    scene_.settings.light_buffer_width = scene_.settings.light_buffer_height = 64;
    scene_.settings.slices = 64;
    scene_.settings.precision = Precision::Float32;
    scene_.settings.background = {0, 0, 0, 0};
    scene_.camera.projection = Projection::Orthographic;
    scene_.camera.position = {0.0, 0.0, 3.0};
    scene_.camera.target = {0.0, 0.0, 0.0};
    scene_.camera.ortho_height = 1.6;
    scene_.lights = {lamp()};
    scene_.tf = wax_tf(std::nullopt, 0.0);
  }
  static Light lamp() {
    Light light;
    light.direction = glm::normalize(glm::dvec3(0.0, -1.0, -0.6));
    light.intensity = 4.0 * kPi;
    return light;
  }
  RenderPlan report(const TransferFunction& tf, bool prune = true) {
    PlanScene s = scene_;
    s.tf = tf;
    s.prune = prune;
    return s.plan().report;
  }

  PlanScene scene_;
};

// Rule (a): indirect light equal to the direct light and no blur → translucency runs as half-angle.
TEST_F(DerivePlan, IndirectLightOnlyWhenItDiffersFromDirect) {
  const RenderPlan chromatic = report(wax_tf(glm::dvec3(0.97, 0.88, 0.72), 0.0));
  EXPECT_TRUE(chromatic.indirect_light);
  EXPECT_EQ(chromatic.technique, Technique::Translucent);
  EXPECT_TRUE(plan_has_buffer(chromatic, "translucency light buffers"));
  EXPECT_TRUE(plan_has_buffer(chromatic, "indirect extinction table"));

  const RenderPlan blurred = report(wax_tf(std::nullopt, 20.0));
  EXPECT_TRUE(blurred.indirect_light);
  EXPECT_EQ(blurred.technique, Technique::Translucent);

  for (const auto& transport : {std::optional<glm::dvec3>{}, std::optional(glm::dvec3(0.7))}) {  // both 1 − α
    const RenderPlan same = report(wax_tf(transport, 0.0));
    EXPECT_FALSE(same.indirect_light);
    EXPECT_EQ(same.requested, Technique::Translucent);
    EXPECT_EQ(same.technique, Technique::HalfAngle);
    EXPECT_FALSE(plan_has_buffer(same, "translucency light buffers"));
    EXPECT_TRUE(plan_has_buffer(same, "light buffer"));
    EXPECT_LT(same.device_bytes, report(wax_tf(transport, 0.0), false).device_bytes);
  }
  // Below 32f the half-angle light pass rounds differently: the translucent path stays, unless the
  // light is dark.
  scene_.settings.precision = Precision::Float16;
  EXPECT_EQ(report(wax_tf(std::nullopt, 0.0)).technique, Technique::Translucent);
  EXPECT_FALSE(report(wax_tf(std::nullopt, 0.0)).indirect_light);
  scene_.lights[0].intensity = 0.0;
  EXPECT_EQ(report(wax_tf(std::nullopt, 0.0)).technique, Technique::HalfAngle);
  scene_.lights[0].intensity = 4.0 * kPi;
  scene_.settings.precision = Precision::Float32;
  // Unpruned, every term is on and the requested technique records.
  const RenderPlan full = report(wax_tf(std::nullopt, 0.0), false);
  EXPECT_TRUE(full.indirect_light);
  EXPECT_TRUE(full.surface_shading);
  EXPECT_TRUE(full.light_passes);
  EXPECT_EQ(full.technique, Technique::Translucent);
  EXPECT_FALSE(full.pruned);
}

// A transport colour within 1e-6 relative of 1 − α is the same model; beyond, it is not.
TEST_F(DerivePlan, IndirectEqualsDirectToRounding) {
  TransferTable table;
  table.entries = {{1, 1, 1, 0.0f}, {1, 1, 1, 0.5f}, {1, 1, 1, 2.0f}};
  EXPECT_TRUE(plan::indirect_equals_direct(table));  // no transport colours at all
  table.indirect = {{0, 0, 0, 0}, {0.5f, 0.5f, 0.5f, 0}, {2.0f, 2.0f, 2.0f, 0}};
  EXPECT_TRUE(plan::indirect_equals_direct(table));
  table.indirect[2].g = 2.0f * (1.0f + 4e-7f);
  EXPECT_TRUE(plan::indirect_equals_direct(table));
  table.indirect[2].g = 2.0f * (1.0f + 1e-5f);
  EXPECT_FALSE(plan::indirect_equals_direct(table));
  table.indirect[2].g = 2.0f;
  table.indirect[0].b = 1e-30f;  // any transport where σ = 0 differs
  EXPECT_FALSE(plan::indirect_equals_direct(table));
}

// Rule (b): the gradient volume and the S term only when the surface weight is > 0.
TEST_F(DerivePlan, SurfaceShadingOnlyWithSurfaceWeight) {
  TransferFunction tf = wax_tf(glm::dvec3(0.97, 0.88, 0.72), 0.0);
  const plan::FramePlan volume_only = [&] { PlanScene s = scene_; s.tf = tf; return s.plan(); }();
  EXPECT_FALSE(volume_only.surface_shading);
  EXPECT_FALSE(plan_has_buffer(volume_only.report, "gradient volume"));
  EXPECT_EQ(volume_only.resource(plan::Resource::GradientVolume), nullptr);
  tf.surface.weight = 0.5;
  const RenderPlan surface = report(tf);
  EXPECT_TRUE(surface.surface_shading);
  EXPECT_TRUE(plan_has_buffer(surface, "gradient volume"));
  EXPECT_EQ(surface.technique, Technique::Translucent);
  // The half-angle eye pass shades surfaces too: without indirect light, surfaces run there.
  TransferFunction plain = wax_tf(std::nullopt, 0.0);
  plain.surface.weight = 0.5;
  const RenderPlan moved = report(plain);
  EXPECT_FALSE(moved.indirect_light);
  EXPECT_TRUE(moved.surface_shading);
  EXPECT_EQ(moved.technique, Technique::HalfAngle);
  EXPECT_TRUE(plan_has_buffer(moved, "gradient volume"));
  // Half-angle itself: the surface term and its gradient volume only with a surface weight.
  scene_.settings.technique = Technique::HalfAngle;
  const RenderPlan shaded = report(plain);
  EXPECT_TRUE(shaded.surface_shading);
  EXPECT_TRUE(plan_has_buffer(shaded, "gradient volume"));
  plain.surface.weight = 0.0;
  const RenderPlan unshaded = report(plain);
  EXPECT_FALSE(unshaded.surface_shading);
  EXPECT_FALSE(plan_has_buffer(unshaded, "gradient volume"));
  EXPECT_NE(plan_term(unshaded, "surface shading")->reason.find("surface weight is 0"), std::string::npos);
}

// Rule (c): a dark light has no light passes, no surface term, no indirect light.
TEST_F(DerivePlan, LightPassesOnlyWhenTheLightCarriesEnergy) {
  TransferFunction tf = wax_tf(glm::dvec3(0.97, 0.88, 0.72), 20.0);
  tf.surface.weight = 0.5;
  scene_.tf = tf;
  for (Technique technique : {Technique::HalfAngle, Technique::Translucent}) {
    scene_.settings.technique = technique;
    const plan::FramePlan lit = scene_.plan();
    EXPECT_TRUE(lit.light_passes);
    EXPECT_GT(lit.report.light_draws, 0);
    for (const auto& [color, intensity] : {std::pair{glm::dvec3(1.0), 0.0}, std::pair{glm::dvec3(0.0), 5.0},
                                           std::pair{glm::dvec3(-1.0, 0.0, -2.0), 5.0}}) {
      scene_.lights[0].color = color;
      scene_.lights[0].intensity = intensity;
      EXPECT_TRUE(plan::light_is_dark(scene_.lights[0]));
      const plan::FramePlan dark = scene_.plan();
      EXPECT_FALSE(dark.light_passes);
      EXPECT_EQ(dark.report.light_draws, 0);
      EXPECT_EQ(dark.report.light_passes_per_slice, 0);
      EXPECT_FALSE(dark.surface_shading);
      EXPECT_FALSE(dark.indirect_light);
      EXPECT_EQ(dark.technique, Technique::HalfAngle);
      EXPECT_TRUE(dark.light.vertices.empty()) << "no light polygons are triangulated";
      PlanScene full = scene_;
      full.prune = false;
      EXPECT_TRUE(full.plan().light_passes);
    }
    scene_.lights = {lamp()};
  }
}

// The report is the plan: slices and draws counted from the plan's own triangles, the buffers and
// the memory total from its resource list, the light's view from the settings.
TEST_F(DerivePlan, ReportIsDerivedFromThePlan) {
  for (Technique technique :
       {Technique::ViewAligned, Technique::AxisAligned, Technique::HalfAngle, Technique::Translucent}) {
    scene_.settings.technique = technique;
    scene_.tf = wax_tf(glm::dvec3(0.97, 0.88, 0.72), 10.0);
    const plan::FramePlan p = scene_.plan();
    const RenderPlan& r = p.report;
    SCOPED_TRACE(to_string(technique));
    EXPECT_EQ(r.technique, p.technique);
    EXPECT_EQ(r.slices, p.slices);
    EXPECT_EQ(p.eye.count.size(), std::size_t(p.slices));
    EXPECT_EQ(p.eye.first.size(), std::size_t(p.slices));
    EXPECT_LE(r.slices_drawn, r.slices);
    EXPECT_GT(r.slices_drawn, 0);
    EXPECT_EQ(r.slices_drawn, nonempty_slices(p.eye));
    for (std::size_t i = 0; i < p.eye.count.size(); ++i) {
      EXPECT_EQ(p.eye.count[i] % 3, 0u);
      EXPECT_LE(p.eye.first[i] + p.eye.count[i], p.eye.vertices.size());
    }
    // Every role at most once; the report lists exactly the resources, in order, and sums them.
    std::set<plan::Resource> roles;
    std::uint64_t sum = 0;
    ASSERT_EQ(r.buffers.size(), p.resources.size());
    for (std::size_t i = 0; i < p.resources.size(); ++i) {
      EXPECT_TRUE(roles.insert(p.resources[i].role).second) << p.resources[i].name;
      EXPECT_EQ(r.buffers[i].name, p.resources[i].name);
      EXPECT_EQ(r.buffers[i].bytes, p.resources[i].bytes());
      EXPECT_GT(r.buffers[i].bytes, 0u) << r.buffers[i].name;
      sum += r.buffers[i].bytes;
    }
    EXPECT_EQ(r.device_bytes, sum);
    const plan::ResourceNeed* eye = p.resource(plan::Resource::EyeBuffer);
    ASSERT_NE(eye, nullptr);
    EXPECT_EQ(eye->bytes(), std::uint64_t(40 * 40 * 16));  // RGBA32F at 32f
    const plan::ResourceNeed* vertices = p.resource(plan::Resource::SliceVertices);
    ASSERT_NE(vertices, nullptr);
    EXPECT_EQ(std::size_t(vertices->width), p.eye.vertices.size() + p.light.vertices.size());
    EXPECT_EQ(vertices->bytes(), 12 * (p.eye.vertices.size() + p.light.vertices.size()));
    EXPECT_EQ(p.resource(plan::Resource::AxisStacks) != nullptr, technique == Technique::AxisAligned);
    EXPECT_EQ(p.resource(plan::Resource::LightBuffer) != nullptr, technique == Technique::HalfAngle);
    EXPECT_EQ(p.resource(plan::Resource::TranslucencyLightBuffers) != nullptr, technique == Technique::Translucent);
  }
}

TEST_F(DerivePlan, HalfAngleDrawsOneEyeAndOneLightPassPerSlice) {
  scene_.settings.technique = Technique::HalfAngle;
  const plan::FramePlan p = scene_.plan();
  const RenderPlan& r = p.report;
  EXPECT_EQ(r.eye_draws, r.slices_drawn);
  EXPECT_EQ(r.eye_passes_per_slice, 1);
  EXPECT_EQ(r.light_passes_per_slice, 1);
  // The light pass after every slice but the last: the last one's light reaches no later slice.
  EXPECT_EQ(p.light.count.size(), std::size_t(p.slices));
  int light_drawn = 0;
  for (std::size_t i = 0; i + 1 < p.light.count.size(); ++i) light_drawn += p.light.count[i] > 0 ? 1 : 0;
  EXPECT_EQ(r.light_draws, light_drawn);
  // The light polygons are the eye's grown by 1.5 light texels: each covers at least its eye slice.
  EXPECT_DOUBLE_EQ(p.light_view.grow_world, 1.5 * scene_.volume.bounds().diagonal() / 64.0);
  for (std::size_t i = 0; i < p.eye.count.size(); ++i) {
    if (p.eye.count[i] > 0) {
      EXPECT_GT(p.light.count[i], 0u) << "slice " << i;
    }
  }
  const plan::ResourceNeed* light = p.resource(plan::Resource::LightBuffer);
  ASSERT_NE(light, nullptr);
  EXPECT_EQ(light->width, 64);
  EXPECT_EQ(light->height, 64);
}

// Without light-buffer settings the light buffer is the image's size, raised towards a texel per
// voxel across the light's view but to at most twice the image's side, in every lit path.
TEST_F(DerivePlan, LightBufferFollowsTheImageAndTheData) {
  scene_.settings.light_buffer_width = scene_.settings.light_buffer_height = 0;
  const plan::VolumeDesc volume = plan::describe(scene_.volume);
  const glm::dvec3 spacing = volume.bounds.size() / glm::dvec3(volume.dims - 1);
  const double voxels = plan::light_view_extent(scene_.lights[0], volume.bounds) /
                        std::min({spacing.x, spacing.y, spacing.z});
  ASSERT_GT(voxels, 40.0);
  ASSERT_LT(voxels, 96.0);
  struct Case {
    int width, height, light_width, light_height;
  };
  const int raised = int(std::ceil(voxels));
  const Case cases[] = {
      {2 * raised, 2 * raised, 2 * raised, 2 * raised},  // finer than the data already: the image's size
      {36, 36, raised, raised},                          // raised to the data's voxels across
      {16, 12, 32, 24},                                  // at most twice the image's side
  };
  for (const Case& c : cases)
    for (Technique technique : {Technique::HalfAngle, Technique::Translucent}) {
      scene_.settings.technique = technique;
      scene_.settings.width = c.width, scene_.settings.height = c.height;
      scene_.tf = wax_tf(glm::dvec3(0.97, 0.88, 0.72), 0.0);
      const plan::FramePlan p = scene_.plan();
      EXPECT_EQ(p.light_view.width, c.light_width) << c.width;
      EXPECT_EQ(p.light_view.height, c.light_height) << c.width;
      const plan::ResourceNeed* light = p.resource(
          technique == Technique::HalfAngle ? plan::Resource::LightBuffer : plan::Resource::TranslucencyLightBuffers);
      ASSERT_NE(light, nullptr);
      EXPECT_EQ(light->width, c.light_width);
      EXPECT_EQ(light->height, c.light_height);
      EXPECT_EQ(light->count, technique == Technique::Translucent ? 2 : 1);
    }
}

// Translucency's light passes are full-screen, limited to the light's view of the drawn box grown
// by four standard deviations of the total blur (and two texels).
TEST_F(DerivePlan, TranslucentLightRegionCoversTheBlur) {
  scene_.settings.technique = Technique::Translucent;
  scene_.tf = wax_tf(glm::dvec3(0.97, 0.88, 0.72), 0.0);
  const plan::FramePlan sharp = scene_.plan();
  scene_.tf = wax_tf(glm::dvec3(0.97, 0.88, 0.72), 30.0);
  const plan::FramePlan blurred = scene_.plan();
  EXPECT_EQ(sharp.light_view.blur_variance_texels, 0.0);
  EXPECT_GT(blurred.light_view.blur_variance_texels, 0.0);
  EXPECT_GT(blurred.light_view.region.area(), sharp.light_view.region.area());
  EXPECT_LE(blurred.light_view.region.area(), 64.0 * 64.0);
  EXPECT_EQ(blurred.report.light_draws, blurred.slices - 1);
  EXPECT_TRUE(blurred.light.vertices.empty()) << "translucency draws its light passes full-screen";
  // Each pass's rectangle lies in the region and holds its predecessor's (what can have changed
  // only grows); the blur's taps reproduce the planned variance.
  const plan::LightView& lv = blurred.light_view;
  ASSERT_EQ(lv.pass_rects.size(), std::size_t(blurred.slices - 1));
  for (std::size_t i = 0; i < lv.pass_rects.size(); ++i) {
    const slicing::PixelRect& r = lv.pass_rects[i];
    EXPECT_EQ(slicing::intersection(r, lv.region), r) << i;
    if (i > 0) {
      EXPECT_EQ(slicing::bounding_union(r, lv.pass_rects[i - 1]), r) << i;
    }
  }
  EXPECT_LT(lv.pass_rects.front().area(), lv.region.area());
  // Each pass samples the medium over its slice's footprint only, a part of its rectangle; most of
  // the rectangles' texels only blur once the blur has spread.
  ASSERT_EQ(lv.pass_footprints.size(), lv.pass_rects.size());
  double sampled = 0.0, drawn = 0.0;
  for (std::size_t i = 0; i < lv.pass_rects.size(); ++i) {
    EXPECT_EQ(slicing::intersection(lv.pass_footprints[i], lv.pass_rects[i]), lv.pass_footprints[i]) << i;
    sampled += lv.pass_footprints[i].area();
    drawn += lv.pass_rects[i].area();
  }
  std::printf("light passes: %.0f texels drawn, %.0f of them sample the medium\n", drawn, sampled);
  EXPECT_LT(sampled, 0.8 * drawn);
  EXPECT_NEAR(2.0 * lv.blur_tap_weight * lv.blur_tap_offset * lv.blur_tap_offset, lv.blur_variance_texels, 1e-12);
  EXPECT_LE(lv.blur_tap_weight, 0.25);
  EXPECT_EQ(sharp.light_view.blur_tap_weight, 0.0);
}

TEST_F(DerivePlan, BlurVariancePerSliceFollowsItsRule) {
  IndirectLight indirect;
  indirect.blur_angle_deg = 0.0;
  EXPECT_EQ(plan::blur_variance_per_slice(indirect, 0.1), 0.0);
  indirect.blur_angle_deg = 20.0;
  indirect.blur_reference_distance = 0.5;
  const double t = std::tan(glm::radians(10.0));
  indirect.rule = BlurRule::Distance;
  // Variance linear in distance: ten slices of 0.01 blur as much as one of 0.1.
  EXPECT_NEAR(10.0 * plan::blur_variance_per_slice(indirect, 0.01), plan::blur_variance_per_slice(indirect, 0.1), 1e-15);
  EXPECT_NEAR(plan::blur_variance_per_slice(indirect, 0.5), 0.5 * 0.5 * t * t, 1e-15);  // σ(D) = D·tan(θ/2)
  indirect.rule = BlurRule::PerSlice;
  EXPECT_NEAR(plan::blur_variance_per_slice(indirect, 0.01), 0.25 * (0.5 * t) * (0.5 * t), 1e-15);
  EXPECT_EQ(plan::blur_variance_per_slice(indirect, 0.01), plan::blur_variance_per_slice(indirect, 0.2));
}

TEST_F(DerivePlan, LitTechniqueNeedsExactlyOneLight) {
  for (Technique technique : {Technique::HalfAngle, Technique::Translucent}) {
    scene_.settings.technique = technique;
    for (std::size_t n : {0, 2}) {
      scene_.lights.assign(n, lamp());
      auto p = scene_.derive();
      ASSERT_FALSE(p.ok());
      EXPECT_EQ(p.error().code, ErrorCode::InvalidArgument);
      EXPECT_NE(p.error().message.find(to_string(technique)), std::string::npos) << p.error().message;
      EXPECT_NE(p.error().message.find("exactly one light"), std::string::npos) << p.error().message;
    }
  }
  // The unlit techniques ignore lights.
  scene_.settings.technique = Technique::ViewAligned;
  scene_.lights.clear();
  EXPECT_TRUE(scene_.derive().ok());
}

// Tight bounds shrink the drawn box to the visible bricks; off, the volume's box is drawn.
TEST_F(DerivePlan, DrawnBoxFollowsTheTightBounds) {
  scene_.volume = test::smooth_blobs(32);
  scene_.tf = test::ramp_tf();
  scene_.tf.points[0].alpha = 0.0;
  scene_.settings.technique = Technique::ViewAligned;
  const plan::FramePlan tight = scene_.plan();
  PlanScene loose = scene_;
  loose.tight_bounds = false;
  const plan::FramePlan whole = loose.plan();
  EXPECT_DOUBLE_EQ(whole.report.drawn_box_fraction, 1.0);
  EXPECT_FALSE(plan_term(whole.report, "tight box")->on);
  EXPECT_LE(tight.report.drawn_box_fraction, 1.0);
  EXPECT_TRUE(plan_term(tight.report, "tight box")->on);
  const glm::dvec3 d = tight.draw_box.size(), f = scene_.volume.bounds().size();
  EXPECT_DOUBLE_EQ(tight.report.drawn_box_fraction, d.x * d.y * d.z / (f.x * f.y * f.z));
  // An invisible table: nothing is drawn.
  for (auto& point : scene_.tf.points) point.alpha = 0.0;
  const plan::FramePlan nothing = scene_.plan();
  EXPECT_EQ(nothing.report.slices_drawn, 0);
  EXPECT_EQ(nothing.report.eye_draws, 0);
  EXPECT_EQ(nothing.fragments, 0.0);
}

TEST_F(DerivePlan, VolumeTextureKeepsTheStoredPrecision) {
  for (const auto& [type, format] : {std::pair{VoxelType::UInt8, "R8_UNORM"}, std::pair{VoxelType::UInt16, "R16_UNORM"},
                                     std::pair{VoxelType::Float32, "R32_SFLOAT"}}) {
    scene_.volume = test::smooth_blobs(16, type);
    const plan::FramePlan p = scene_.plan();
    ASSERT_FALSE(p.report.buffers.empty());
    EXPECT_EQ(p.report.buffers[0].name, "volume");
    EXPECT_EQ(p.report.buffers[0].format, format);
    EXPECT_EQ(p.report.buffers[0].bytes, 16u * 16u * 16u * (type == VoxelType::UInt8 ? 1u : type == VoxelType::UInt16 ? 2u : 4u));
  }
}

// Early termination's rules; early_termination_test.cpp checks the terminated images.
class DeriveTermination : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_.volume = test::dense_ball(40);
    scene_.tf = test::dense_tf();
    scene_.settings.width = scene_.settings.height = 48;
    scene_.settings.slices = 256;
    scene_.settings.precision = Precision::Float32;
    scene_.settings.light_buffer_width = scene_.settings.light_buffer_height = 96;
    scene_.camera = Camera::fit(scene_.volume.bounds(), view_, Projection::Perspective, 1.0);
    scene_.lights = {light_at(30.0)};
    scene_.force_early_termination = true;
  }
  Light light_at(double degrees) const {
    const double a = glm::radians(degrees);
    const glm::dvec3 v = glm::normalize(view_);
    const glm::dvec3 side = glm::normalize(glm::cross(glm::dvec3(0, 1, 0), v));
    Light light;
    light.direction = std::cos(a) * v + std::sin(a) * side;
    light.intensity = 4.0 * kPi;
    return light;
  }
  plan::FramePlan plan(Technique technique, double opacity = 0.999) {
    PlanScene s = scene_;
    s.settings.technique = technique;
    s.settings.termination_opacity = opacity;
    if (technique == Technique::Translucent)
      for (auto& p : s.tf.points) p.transport = glm::dvec3(0.9, 0.8, 0.7);
    return s.plan();
  }
  static std::string reason(const plan::FramePlan& p) {
    const PlanTerm* t = plan_term(p.report, "early termination");
    return t ? t->reason : "(no term)";
  }

  glm::dvec3 view_{-0.3, -0.4, -1.0};
  PlanScene scene_;
};

TEST_F(DeriveTermination, OnWhereItCanRunWithItsMaskAndSchedule) {
  for (Technique technique : {Technique::ViewAligned, Technique::HalfAngle, Technique::Translucent}) {
    SCOPED_TRACE(to_string(technique));
    const plan::FramePlan on = plan(technique);
    EXPECT_TRUE(on.report.early_termination) << reason(on);
    ASSERT_TRUE(on.termination.has_value());
    EXPECT_EQ(on.termination->interval, technique == Technique::ViewAligned ? 16 : 8);
    EXPECT_GE(double(on.termination->threshold), 0.999);
    EXPECT_GT(on.termination->footprint.area(), 0.0);
    EXPECT_LE(on.termination->footprint.area(), 48.0 * 48.0);
    const plan::ResourceNeed* mask = on.resource(plan::Resource::TerminationMask);
    ASSERT_NE(mask, nullptr);
    EXPECT_EQ(mask->format, plan::TexelFormat::D24UnormS8Uint);
    EXPECT_EQ(mask->width, 48);

    const plan::FramePlan threshold_one = plan(technique, 1.0);
    EXPECT_FALSE(threshold_one.report.early_termination);
    EXPECT_FALSE(threshold_one.termination.has_value());
    EXPECT_NE(reason(threshold_one).find("opacity 1"), std::string::npos) << reason(threshold_one);
    EXPECT_EQ(threshold_one.resource(plan::Resource::TerminationMask), nullptr);

    scene_.early_termination = false;
    const plan::FramePlan tuning_off = plan(technique);
    scene_.early_termination = true;
    EXPECT_FALSE(tuning_off.report.early_termination);
    EXPECT_NE(reason(tuning_off).find("EngineTuning"), std::string::npos) << reason(tuning_off);
    EXPECT_LT(tuning_off.report.device_bytes, on.report.device_bytes);

    scene_.termination_mask.reset();
    const plan::FramePlan no_stencil = plan(technique);
    scene_.termination_mask = plan::TexelFormat::D24UnormS8Uint;
    EXPECT_FALSE(no_stencil.report.early_termination);
    EXPECT_NE(reason(no_stencil).find("stencil"), std::string::npos) << reason(no_stencil);
  }
  // View-aligned: one back-to-front draw off, one draw per chunk of slices on.
  const plan::FramePlan view_on = plan(Technique::ViewAligned);
  EXPECT_EQ(view_on.report.eye_draws, (view_on.report.slices_drawn + 15) / 16);
  EXPECT_EQ(plan(Technique::ViewAligned, 1.0).report.eye_draws, 1);
  // Axis-aligned composites back to front.
  const plan::FramePlan axis = plan(Technique::AxisAligned);
  EXPECT_FALSE(axis.report.early_termination);
  EXPECT_NE(reason(axis).find("axis-aligned"), std::string::npos) << reason(axis);
}

TEST_F(DeriveTermination, ThresholdIsNeverBelowTheOpacity) {
  for (double opacity : {0.5, 0.9, 0.99, 0.999, 0.9999999, 0.1 + 0.2}) {
    const float t = plan::termination_threshold(opacity);
    EXPECT_GE(double(t), opacity);
    EXPECT_LT(double(std::nextafter(t, 0.0f)), opacity) << "the smallest such float";
  }
}

// A light facing the camera turns the half-angle eye order back to front: nothing to terminate.
TEST_F(DeriveTermination, BackToFrontHalfAngleKeepsItOff) {
  for (Technique technique : {Technique::HalfAngle, Technique::Translucent}) {
    scene_.lights = {light_at(150.0)};
    const plan::FramePlan back = plan(technique);
    EXPECT_FALSE(back.half_angle.eye_front_to_back);
    EXPECT_FALSE(back.report.early_termination);
    EXPECT_NE(reason(back).find("back to front"), std::string::npos) << reason(back);
    EXPECT_EQ(back.resource(plan::Resource::TerminationMask), nullptr);
    scene_.lights = {light_at(30.0)};
    EXPECT_TRUE(plan(technique).report.early_termination);
  }
}

TEST_F(DeriveTermination, OffWhereNoRayCanSaturateOrNoPassWouldRun) {
  // Material too faint for any ray to reach the threshold.
  for (auto& p : scene_.tf.points) p.alpha *= 0.002;
  const plan::FramePlan faint = plan(Technique::ViewAligned);
  EXPECT_FALSE(faint.report.early_termination);
  EXPECT_NE(reason(faint).find("no ray reaches"), std::string::npos) << reason(faint);
  for (auto& p : scene_.tf.points) p.alpha /= 0.002;
  // No more drawn slices than one interval, even when forced.
  scene_.settings.slices = 12;
  const plan::FramePlan few = plan(Technique::ViewAligned);
  EXPECT_FALSE(few.report.early_termination);
  EXPECT_NE(reason(few).find("no saturation pass"), std::string::npos) << reason(few);
}

// Unforced, the estimate decides and the reason says what it predicted: an opaque ball filling
// its box pays, a thin scene does not.
TEST_F(DeriveTermination, EstimateDecidesWhenNotForced) {
  scene_.force_early_termination = false;
  for (auto& p : scene_.tf.points) p.alpha = std::min(1.0, 3.0 * p.alpha);
  scene_.volume = test::dense_ball(40, 0.95);  // fills the box: most eye fragments lie behind saturation
  for (Technique technique : {Technique::ViewAligned, Technique::HalfAngle, Technique::Translucent}) {
    const plan::FramePlan p = plan(technique);
    EXPECT_TRUE(p.report.early_termination) << to_string(technique) << ": " << reason(p);
    EXPECT_NE(reason(p).find("predicted"), std::string::npos) << reason(p);
  }
  // Without the coarse copy to estimate from, it runs wherever it can.
  scene_.estimate = false;
  const plan::FramePlan unestimated = plan(Technique::ViewAligned);
  EXPECT_TRUE(unestimated.report.early_termination);
  EXPECT_EQ(reason(unestimated).find("predicted"), std::string::npos) << reason(unestimated);
}

// Pre-integration: asked for, it runs where it can; on auto only for a sharp transfer function
// whose slabs are not transparent; never for axis-aligned slicing or translucency's indirect light.
TEST_F(DerivePlan, PreintegrationWhereAskedOrWhereTheTransferFunctionIsSharp) {
  TransferFunction band;
  band.normalized = true;
  band.reference_length = 0.02;
  band.points = {{0.0, glm::dvec3(1.0), 0.0}, {0.40, glm::dvec3(1.0), 0.0}, {0.42, glm::dvec3(1.0), 0.9},
                 {0.44, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(1.0), 0.0}};
  TransferFunction smooth = band;
  smooth.points = {{0.0, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(1.0), 0.6}};
  const auto plan_for = [&](Technique technique, Preintegration asked, const TransferFunction& tf) {
    PlanScene s = scene_;
    s.settings.technique = technique;
    s.settings.preintegration = asked;
    s.tf = tf;
    return s.plan();
  };
  for (Technique t : {Technique::ViewAligned, Technique::HalfAngle}) {
    const plan::FramePlan on = plan_for(t, Preintegration::On, smooth);
    EXPECT_TRUE(on.preintegrated && on.report.preintegrated);
    ASSERT_NE(on.resource(plan::Resource::PreintegratedTable), nullptr);
    EXPECT_EQ(on.resource(plan::Resource::PreintegratedTable)->width, 1024);
    EXPECT_TRUE(plan_has_buffer(on.report, "pre-integrated table"));
    EXPECT_FALSE(plan_for(t, Preintegration::Off, band).preintegrated);
    const plan::FramePlan sharp = plan_for(t, Preintegration::Auto, band);
    EXPECT_TRUE(sharp.preintegrated) << plan_term(sharp.report, "pre-integration")->reason;
    EXPECT_NE(plan_term(sharp.report, "pre-integration")->reason.find("auto: σ changes by"), std::string::npos);
    const plan::FramePlan gentle = plan_for(t, Preintegration::Auto, smooth);
    EXPECT_FALSE(gentle.preintegrated);
    EXPECT_NE(plan_term(gentle.report, "pre-integration")->reason.find("smooth"), std::string::npos);
    EXPECT_EQ(gentle.resource(plan::Resource::PreintegratedTable), nullptr);
  }
  EXPECT_FALSE(plan_for(Technique::AxisAligned, Preintegration::On, band).preintegrated);
  const plan::FramePlan translucent = plan_for(Technique::Translucent, Preintegration::On, wax_tf(glm::dvec3(0.9, 0.8, 0.7), 10.0));
  EXPECT_EQ(translucent.technique, Technique::Translucent);
  EXPECT_FALSE(translucent.preintegrated);
}

// Precision::Auto: 32f on a CPU driver; on a GPU 16f for at most 256 view-aligned or half-angle
// slices, 32f beyond or for translucency; a named precision passes through with no reason.
TEST(ChoosePrecision, FollowsTheDeviceAndTheSliceCount) {
  const Box box{glm::dvec3(0.0), glm::dvec3(1.0)};
  RenderSettings s;
  s.precision = Precision::Auto;
  s.technique = Technique::HalfAngle;
  s.slices = 256;
  const plan::PrecisionChoice cpu = plan::choose_precision(s, true, box);
  EXPECT_EQ(cpu.settings.precision, Precision::Float32);
  EXPECT_NE(cpu.reason.find("CPU driver"), std::string::npos);
  EXPECT_EQ(plan::choose_precision(s, false, box).settings.precision, Precision::Float16);
  s.slices = 257;
  EXPECT_EQ(plan::choose_precision(s, false, box).settings.precision, Precision::Float32);
  s.slices = 64;
  s.sample_distance_world = std::sqrt(3.0) / 1000.0;  // ~1000 slices across the diagonal
  EXPECT_EQ(plan::choose_precision(s, false, box).settings.precision, Precision::Float32);
  s.sample_distance_world = 0.0;
  s.technique = Technique::Translucent;
  EXPECT_EQ(plan::choose_precision(s, false, box).settings.precision, Precision::Float32);
  s.precision = Precision::Unorm8;
  const plan::PrecisionChoice named = plan::choose_precision(s, true, box);
  EXPECT_EQ(named.settings.precision, Precision::Unorm8);
  EXPECT_TRUE(named.reason.empty());
}

TEST_F(DerivePlan, PrecisionTermSaysWhatTheBuffersAreAndWhy) {
  PlanScene s = scene_;
  s.settings.precision = Precision::Float16;
  const RenderPlan named = s.plan().report;
  EXPECT_EQ(named.precision, Precision::Float16);
  EXPECT_EQ(plan_term(named, "buffer precision")->reason, "16f as asked");
  s.settings.precision = Precision::Auto;
  EXPECT_FALSE(s.derive().ok());  // the engine chooses before planning
}

}  // namespace
}  // namespace vkvol
