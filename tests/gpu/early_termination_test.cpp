// Early ray termination: front-to-back eye passes stop pixels whose alpha reached
// RenderSettings::termination_opacity A. The bound (docs/MODEL.md): per colour channel a stopped
// pixel differs from the unterminated one by at most (1 − A)·max(c, b), c the channel's largest
// radiance per unit opacity behind it and b the premultiplied background; alpha by at most 1 − A.
// Whether it runs is predicted from the scene (termination_estimate.h); the image tests force it on.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "plan/termination_estimate.h"
#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/reference.h"
#include "vkvol/scene.h"
#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

using test::dense_ball;
using test::dense_tf;
using test::GpuTest;
using test::plan_has_buffer;
using test::plan_term;

constexpr double kPi = 3.14159265358979323846;
// Float32 rounding between the two compositing orders (view-aligned turns from "over" back to
// front into "under" front to back when terminating): measured ≤ 2e-6 here.
constexpr double kFloatNoise = 2e-5;

Light light_at(glm::dvec3 view, double degrees) {
  const double a = glm::radians(degrees);
  const glm::dvec3 v = glm::normalize(view);
  const glm::dvec3 side = glm::normalize(glm::cross(glm::dvec3(0, 1, 0), v));
  Light light;
  light.direction = std::cos(a) * v + std::sin(a) * side;
  light.intensity = 4.0 * kPi;  // isotropic phase 1/4π: radiance per unit opacity ≤ the colour
  return light;
}

struct Case {
  const char* name;
  Technique technique;
};
const Case kCases[] = {{"view-aligned", Technique::ViewAligned},
                       {"half-angle", Technique::HalfAngle},
                       {"translucent", Technique::Translucent}};

class EarlyTermination : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    volume_ = dense_ball(40);
    ASSERT_TRUE(engine().set_volume(volume_).ok());
    settings_.width = settings_.height = 48;
    settings_.slices = 256;
    settings_.precision = Precision::Float32;
    settings_.background = {0.2, 0.3, 0.4, 1.0};
    settings_.light_buffer_width = settings_.light_buffer_height = 96;
    camera_ = Camera::fit(volume_.bounds(), view_, Projection::Perspective, 1.0);
    light_ = light_at(view_, 30.0);  // from behind the camera: the eye composites front to back
  }
  void TearDown() override {
    set_tuning(engine(), EngineTuning{});
    GpuTest::TearDown();
  }
  // Translucency with a chromatic transport colour, so it records its own path (not half-angle).
  TransferFunction tf_for(Technique technique) const {
    TransferFunction tf = dense_tf();
    if (technique == Technique::Translucent)
      for (auto& p : tf.points) p.transport = glm::dvec3(0.9, 0.8, 0.7);
    return tf;
  }
  RenderSettings settings_for(Technique technique, double opacity) const {
    RenderSettings s = settings_;
    s.technique = technique;
    s.termination_opacity = opacity;
    return s;
  }
  // `terminate`: forced on wherever it can run (the ball is near the estimate's break-even point).
  Image render(Technique technique, double opacity, bool terminate) {
    EngineTuning tuning;
    tuning.early_termination = terminate;
    tuning.force_early_termination = terminate;
    set_tuning(engine(), tuning);
    auto image = engine().render(tf_for(technique), camera_, {&light_, 1}, settings_for(technique, opacity));
    set_tuning(engine(), EngineTuning{});
    EXPECT_TRUE(image.ok()) << image.error().message;
    if (!image.ok()) return Image(settings_.width, settings_.height);
    EXPECT_TRUE(image->all_finite());
    return std::move(image).value();
  }
  RenderPlan plan(Technique technique, double opacity = 0.999, bool terminate = true) {
    EngineTuning tuning;
    tuning.early_termination = terminate;
    tuning.force_early_termination = terminate;
    set_tuning(engine(), tuning);
    auto p = engine().plan(tf_for(technique), camera_, {&light_, 1}, settings_for(technique, opacity));
    set_tuning(engine(), EngineTuning{});
    EXPECT_TRUE(p.ok()) << p.error().message;
    return p.ok() ? std::move(p).value() : RenderPlan{};
  }
  // (1 − A)·max(c, b) per colour channel, 1 − A for alpha: c the largest colour of the table
  // (times p·L ≤ 1 for the lit techniques), b the premultiplied background.
  std::array<double, 4> bound(double opacity) const {
    std::array<double, 4> b{};
    for (int c = 0; c < 3; ++c) {
      double colour = 0.0;
      for (const auto& p : dense_tf().points) colour = std::max(colour, p.color[c]);
      b[std::size_t(c)] = (1.0 - opacity) * std::max(colour, settings_.background[c] * settings_.background.a);
    }
    b[3] = 1.0 - opacity;
    return b;
  }

  glm::dvec3 view_{-0.3, -0.4, -1.0};
  Volume volume_;
  RenderSettings settings_;
  Camera camera_;
  Light light_;
};

// Terminated against unterminated, per pixel and channel: within the bound at the default 0.999,
// and at 0.5 visibly different (termination happened) yet within that threshold's bound.
TEST_F(EarlyTermination, StaysWithinTheBoundAndDoesTerminate) {
  for (const Case& c : kCases) {
    const RenderPlan p = plan(c.technique);
    ASSERT_TRUE(p.early_termination) << c.name;
    EXPECT_EQ(p.technique, c.technique) << "translucency must record its own path here";
    const Image off = render(c.technique, 0.999, false);
    for (double opacity : {0.999, 0.5}) {
      const Image on = render(c.technique, opacity, true);
      const ImageError e = compare_images(on, off);
      const std::array<double, 4> b = bound(opacity);
      std::printf("%-12s A = %.3f: max |on - off| (r g b a) %.2e %.2e %.2e %.2e, bound %.2e %.2e %.2e %.2e\n", c.name,
                  opacity, e.max_abs[0], e.max_abs[1], e.max_abs[2], e.max_abs[3], b[0], b[1], b[2], b[3]);
      for (int ch = 0; ch < 4; ++ch)
        EXPECT_LE(e.max_abs[ch], b[std::size_t(ch)] + kFloatNoise) << c.name << " A = " << opacity << " channel " << ch;
      if (opacity == 0.5) {
        const double largest = *std::max_element(e.max_abs, e.max_abs + 4);
        EXPECT_GT(largest, 1e-3) << c.name << ": at A = 0.5 pixels must have stopped (else nothing terminated)";
      }
    }
  }
}

// Against the double-precision reference the terminated image is no worse than the unterminated
// one plus the bound, per channel (max abs error).
TEST_F(EarlyTermination, ReferenceErrorGrowsByAtMostTheBound) {
  settings_.width = settings_.height = 32;
  for (const Case& c : {kCases[0], kCases[1]}) {
    ReferenceOptions options;
    options.step_world = 0.005;
    options.light_rays = 128;
    auto ref = render_reference(volume_, tf_for(c.technique), camera_, {&light_, 1}, settings_for(c.technique, 1.0),
                                options);
    ASSERT_TRUE(ref.ok()) << ref.error().message;
    const ImageError off = compare_images(render(c.technique, 0.999, false), *ref);
    for (double opacity : {0.999, 0.5}) {
      const ImageError on = compare_images(render(c.technique, opacity, true), *ref);
      const std::array<double, 4> b = bound(opacity);
      std::printf("%-12s A = %.3f: max error vs reference, off %.2e %.2e %.2e, on %.2e %.2e %.2e (rel. RMSE %.2e / %.2e)\n",
                  c.name, opacity, off.max_abs[0], off.max_abs[1], off.max_abs[2], on.max_abs[0], on.max_abs[1],
                  on.max_abs[2], off.relative_rmse, on.relative_rmse);
      for (int ch = 0; ch < 4; ++ch)
        EXPECT_LE(on.max_abs[ch], off.max_abs[ch] + b[std::size_t(ch)] + kFloatNoise)
            << c.name << " A = " << opacity << " channel " << ch;
    }
  }
}

// A light facing the camera turns the half-angle eye order back to front: nothing to terminate.
TEST_F(EarlyTermination, BackToFrontHalfAngleKeepsItOff) {
  for (Technique technique : {Technique::HalfAngle, Technique::Translucent}) {
    light_ = light_at(view_, 150.0);
    const RenderPlan back = plan(technique);
    const PlanTerm* t = plan_term(back, "early termination");
    ASSERT_NE(t, nullptr);
    EXPECT_FALSE(t->on);
    EXPECT_NE(t->reason.find("back to front"), std::string::npos) << t->reason;
    EXPECT_FALSE(back.early_termination);
    EXPECT_FALSE(plan_has_buffer(back, "termination mask"));
    const Image image = render(technique, 0.5, true);  // renders, unterminated
    EXPECT_LT(compare_images(image, render(technique, 0.5, false)).max_abs[0], 1e-7);
    light_ = light_at(view_, 30.0);
    EXPECT_TRUE(plan(technique).early_termination);
  }
}

// The plan's own choice (no forcing): an opaque ball filling the box, where most eye fragments
// lie behind the saturation point, turns it on for every technique and says what it predicted.
// (The fixture's ball covers too little of its box at 48² for the passes to pay.)
TEST_F(EarlyTermination, PredictionTurnsItOnForAnOpaqueBall) {
  ASSERT_TRUE(engine().set_volume(dense_ball(40, 0.95)).ok());
  TransferFunction opaque = dense_tf();
  for (auto& p : opaque.points) p.alpha = std::min(1.0, 3.0 * p.alpha);  // 0.9 per 0.05 at the core
  for (const Case& c : kCases) {
    if (c.technique == Technique::Translucent)
      for (auto& p : opaque.points) p.transport = glm::dvec3(0.9, 0.8, 0.7);
    auto p = engine().plan(opaque, camera_, {&light_, 1}, settings_for(c.technique, 0.999));
    ASSERT_TRUE(p.ok()) << p.error().message;
    const PlanTerm* t = plan_term(*p, "early termination");
    std::printf("%-12s opaque ball: %s\n", c.name, t->reason.c_str());
    EXPECT_TRUE(p->early_termination) << c.name << ": " << t->reason;
    EXPECT_NE(t->reason.find("predicted"), std::string::npos) << t->reason;
  }
}

// The demo cloud (scenes/demo.json at n = 48): a quarter of its eye fragments lie behind a
// saturation point, too few to pay for the passes. Forcing still turns it on.
TEST_F(EarlyTermination, PredictionTurnsItOffForTheDemoCloud) {
  auto scene = load_scene_file(std::string(VKVOL_SOURCE_DIR) + "/scenes/demo.json");
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  auto cloud = load_volume("demo:cloud?n=48");
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  ASSERT_TRUE(engine().set_volume(*cloud).ok());
  const Camera camera = scene->camera.resolve(cloud->bounds(), 1.0).value();
  RenderSettings s = scene->render;
  s.width = s.height = 128;
  for (Technique technique : {Technique::ViewAligned, Technique::HalfAngle}) {
    s.technique = technique;
    auto p = engine().plan(*scene->transfer_function, camera, scene->lights, s);
    ASSERT_TRUE(p.ok()) << p.error().message;
    const PlanTerm* t = plan_term(*p, "early termination");
    std::printf("%-12s demo cloud: %s\n", to_string(technique), t->reason.c_str());
    EXPECT_FALSE(p->early_termination) << t->reason;
    EXPECT_NE(t->reason.find("predicted"), std::string::npos) << t->reason;
    EXPECT_NE(t->reason.find("would cost more"), std::string::npos) << t->reason;
    EXPECT_FALSE(plan_has_buffer(*p, "termination mask"));

    EngineTuning forced;
    forced.force_early_termination = true;
    set_tuning(engine(), forced);
    auto f = engine().plan(*scene->transfer_function, camera, scene->lights, s);
    set_tuning(engine(), EngineTuning{});
    ASSERT_TRUE(f.ok());
    EXPECT_TRUE(f->early_termination) << plan_term(*f, "early termination")->reason;
    EXPECT_NE(plan_term(*f, "early termination")->reason.find("forced"), std::string::npos);
  }
}

// The coarse copy predicts what the full-resolution volume would (the estimate's accuracy), and
// the estimate costs about half a millisecond per frame at 512², 256 slices.
TEST(TerminationEstimate, CoarseMatchesFullResolutionAndIsCheap) {
  auto scene = load_scene_file(std::string(VKVOL_SOURCE_DIR) + "/scenes/demo.json");
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  const int n = 96;
  auto cloud = load_volume("demo:cloud?n=" + std::to_string(n));
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  const Box box = cloud->bounds();
  const TransferTable table = scene->transfer_function->bake(cloud->value_min(), cloud->value_max());
  const Camera camera = scene->camera.resolve(box, 1.0).value();
  const CameraMatrices matrices = camera_matrices(camera, box, 1.0);
  const plan::EyeSlicing slicing{matrices, camera.view_dir(), camera.view_dir(), box.diagonal() / 256, box,
                                   512, 512, 256, 16};
  const double needed_depth = -std::log1p(-0.999);

  const auto start = std::chrono::steady_clock::now();
  const plan::CoarseVolume coarse = plan::CoarseVolume::average(VoxelRows(*cloud));
  const double average_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const plan::CoarseVolume full = plan::CoarseVolume::average(VoxelRows(*cloud), n);
  double estimate_ms = 1e30;
  plan::TerminationEstimate e;
  for (int i = 0; i < 5; ++i) {  // the fastest of five: others share this machine
    const auto t0 = std::chrono::steady_clock::now();
    e = plan::estimate_termination(coarse, table, slicing, needed_depth, false);
    estimate_ms = std::min(estimate_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  const plan::TerminationEstimate f = plan::estimate_termination(full, table, slicing, needed_depth, false);
  std::printf("demo cloud n=%d: saved %.3f (full resolution %.3f), saturated rays %.3f (%.3f), first slice %d (%d); "
              "estimate %.2f ms, coarse copy %.1f ms\n",
              n, e.saved_fraction(), f.saved_fraction(), e.saturated_rays, f.saturated_rays, e.first_saturated_slice,
              f.first_saturated_slice, estimate_ms, average_ms);
  EXPECT_NEAR(e.saved_fraction(), f.saved_fraction(), 0.03);
  EXPECT_NEAR(e.saturated_rays, f.saturated_rays, 0.05);
  EXPECT_GT(e.saved_fraction(), 0.0);
  EXPECT_LT(estimate_ms, 20.0);  // ~0.5 ms measured; generous for debug builds and shared cores
}

// The threshold is validated.
TEST_F(EarlyTermination, OpacityOutsideTheRangeIsRejected) {
  for (double bad : {0.0, -0.5, 1.5, std::nan("")}) {
    auto image = engine().render(dense_tf(), camera_, settings_for(Technique::ViewAligned, bad));
    ASSERT_FALSE(image.ok()) << bad;
    EXPECT_NE(image.error().message.find("termination_opacity"), std::string::npos);
  }
}

}  // namespace
}  // namespace vkvol
