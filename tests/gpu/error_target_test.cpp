// Error targets (vkvol/error_target.h): on the demo scenes, with each scene's own technique and
// emission–absorption, the chosen settings' error against the CPU reference is under the target
// at three targets, and a looser target never costs more slices.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "test_support.h"
#include "vkvol/error_target.h"
#include "vkvol/reference.h"
#include "vkvol/scene.h"

namespace vkvol {
namespace {

struct SceneCase {
  const char* name;
  const char* scene;   // under scenes/
  const char* volume;  // a smaller demo volume than the scene's, for test time
  Technique technique;
  double targets[3];   // loosest first
  // A reference converged well below the tightest target: the sharp isosurface of the
  // Marschner–Lobb scene needs a finer light table and step than the default (192 rays: 3 %
  // from its own refinement at n = 48; 384 rays and half the step: 0.9 %).
  int light_rays = 192;
  double step_scale = 1.0;  // of the reference's default step
};

// Each scene file's technique, and view-aligned (emission–absorption) on two of them.
const SceneCase kCases[] = {
    {"CloudHalfAngle", "demo.json", "demo:cloud?n=48", Technique::HalfAngle, {0.05, 0.02, 0.01}},
    {"CloudViewAligned", "demo.json", "demo:cloud?n=48", Technique::ViewAligned, {0.05, 0.02, 0.01}},
    {"MarschnerLobbViewAligned", "marschner-lobb.json", "demo:marschner-lobb?n=48", Technique::ViewAligned,
     {0.05, 0.02, 0.01}},
    {"ShellHalfAngle", "shell.json", "demo:shell?n=48", Technique::HalfAngle, {0.05, 0.02, 0.01}},
    {"WaxTranslucent", "wax.json", "demo:wax?n=48", Technique::Translucent, {0.08, 0.05, 0.03}, 384, 0.5},
};

class ErrorTarget : public test::GpuTest, public ::testing::WithParamInterface<SceneCase> {};

TEST_P(ErrorTarget, ChosenSettingsMeetTheTargetAgainstTheReference) {
  const SceneCase& c = GetParam();
  auto loaded = load_scene_file(std::string(VKVOL_SOURCE_DIR) + "/scenes/" + c.scene);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  Scene scene = std::move(loaded).value();
  auto volume = load_volume(c.volume);
  ASSERT_TRUE(volume.ok()) << volume.error().message;
  ASSERT_TRUE(scene.transfer_function.has_value());
  const TransferFunction& tf = *scene.transfer_function;
  ASSERT_TRUE(engine().set_volume(*volume).ok());

  RenderSettings base = scene.render;
  base.technique = c.technique;
  base.width = base.height = 64;  // the light buffer follows: 64² unless the choice raises it
  const Camera camera = scene.camera.resolve(volume->bounds(), 1.0).value();
  ReferenceOptions reference_options;
  reference_options.light_rays = c.light_rays;
  const glm::dvec3 spacing = volume->spacing();
  reference_options.step_world = c.step_scale * 0.25 * std::min({spacing.x, spacing.y, spacing.z});
  auto reference = render_reference(*volume, tf, camera, scene.lights, base, reference_options);
  ASSERT_TRUE(reference.ok()) << reference.error().message;

  int looser_slices = 0;
  for (double target : c.targets) {
    auto choice = choose_for_error(engine(), *volume, tf, camera, scene.lights, base, target);
    ASSERT_TRUE(choice.ok()) << choice.error().message;
    auto image = engine().render(tf, camera, scene.lights, choice->settings);
    ASSERT_TRUE(image.ok()) << image.error().message;
    const double measured = compare_images(*image, *reference).relative_rmse;
    std::printf("%s target %.3g: %s; measured %.4f\n", c.name, target, describe(*choice).c_str(), measured);
    EXPECT_TRUE(choice->reachable) << choice->warning;
    EXPECT_LE(measured, target) << describe(*choice);
    EXPECT_GE(choice->settings.slices, looser_slices) << "a tighter target chose fewer slices";
    looser_slices = choice->settings.slices;
  }
}

INSTANTIATE_TEST_SUITE_P(DemoScenes, ErrorTarget, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<SceneCase>& p) { return std::string(p.param.name); });

// The choice falls as the target loosens (strictly, over a 10× range) on a scene whose slicing
// error dominates; targets outside (0, 1) are errors.
TEST_F(ErrorTarget, LooserTargetFewerSlicesAndBadTargetsFail) {
  auto volume = load_volume("demo:cloud?n=48");
  ASSERT_TRUE(volume.ok());
  ASSERT_TRUE(engine().set_volume(*volume).ok());
  auto scene = load_scene_file(std::string(VKVOL_SOURCE_DIR) + "/scenes/demo.json");
  ASSERT_TRUE(scene.ok());
  RenderSettings base = scene->render;
  base.technique = Technique::ViewAligned;
  base.width = base.height = 64;
  const Camera camera = scene->camera.resolve(volume->bounds(), 1.0).value();
  const TransferFunction& tf = *scene->transfer_function;
  auto loose = choose_for_error(engine(), *volume, tf, camera, {}, base, 0.02);
  auto tight = choose_for_error(engine(), *volume, tf, camera, {}, base, 0.002);
  ASSERT_TRUE(loose.ok() && tight.ok());
  EXPECT_LT(loose->settings.slices, tight->settings.slices);
  EXPECT_LE(loose->predicted_error, 0.02 / ErrorTargetOptions{}.safety + 1e-12);

  EXPECT_FALSE(choose_for_error(engine(), *volume, tf, camera, {}, base, 0.0).ok());
  EXPECT_FALSE(choose_for_error(engine(), *volume, tf, camera, {}, base, -1.0).ok());
  EXPECT_FALSE(choose_for_error(engine(), *volume, tf, camera, {}, base, 1.0).ok());
}

// A calibration image a quarter of the final width blurs the shell's thin, nearly opaque wall: the
// slice error it predicts is ten times too small. The full-size check measures the chosen count
// against twice it at 64² and raises the count until the target holds.
TEST_F(ErrorTarget, FullSizeCheckHoldsTheTargetWhereTheCalibrationImageIsSmall) {
  auto volume = load_volume("demo:shell?n=48");
  ASSERT_TRUE(volume.ok());
  ASSERT_TRUE(engine().set_volume(*volume).ok());
  auto scene = load_scene_file(std::string(VKVOL_SOURCE_DIR) + "/scenes/shell.json");
  ASSERT_TRUE(scene.ok());
  RenderSettings base = scene->render;
  base.technique = Technique::ViewAligned;
  base.width = base.height = 64;
  const Camera camera = scene->camera.resolve(volume->bounds(), 1.0).value();
  // A bone-like step: nearly opaque within 5 % of the value range.
  TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = 0.02;
  tf.points = {{0.0, {0.9, 0.85, 0.8}, 0.0}, {0.45, {0.9, 0.85, 0.8}, 0.0}, {0.5, {0.95, 0.9, 0.85}, 0.9},
               {1.0, {0.95, 0.9, 0.85}, 0.9}};
  auto reference = render_reference(*volume, tf, camera, {}, base, {});
  ASSERT_TRUE(reference.ok()) << reference.error().message;
  const double target = 0.01;
  for (bool check : {false, true}) {
    ErrorTargetOptions options;
    options.calibration_width = 16;
    options.full_size_check = check;
    auto choice = choose_for_error(engine(), *volume, tf, camera, {}, base, target, options);
    ASSERT_TRUE(choice.ok()) << choice.error().message;
    auto image = engine().render(tf, camera, {}, choice->settings);
    ASSERT_TRUE(image.ok()) << image.error().message;
    const double measured = compare_images(*image, *reference).relative_rmse;
    std::printf("full-size check %s: %s; measured %.4f\n", check ? "on" : "off", describe(*choice).c_str(), measured);
    if (check) {
      EXPECT_GT(choice->full_size_slice_error, 0.0);
      EXPECT_LE(measured, target);
    } else {
      // The scene is one the small image misjudges (16 slices, 5.5 % measured): what the check is for.
      EXPECT_GT(measured, target);
    }
  }
}

// A light buffer held at 16² cannot reach 0.2 %: the choice says so, with the floor that stops it,
// and still returns settings that render.
TEST_F(ErrorTarget, UnreachableTargetIsReportedNotAnError) {
  auto volume = load_volume("demo:cloud?n=48");
  ASSERT_TRUE(volume.ok());
  ASSERT_TRUE(engine().set_volume(*volume).ok());
  auto scene = load_scene_file(std::string(VKVOL_SOURCE_DIR) + "/scenes/demo.json");
  ASSERT_TRUE(scene.ok());
  RenderSettings base = scene->render;
  base.width = base.height = 64;
  base.light_buffer_width = base.light_buffer_height = 16;
  ErrorTargetOptions options;
  options.max_light_buffer = 16;
  const Camera camera = scene->camera.resolve(volume->bounds(), 1.0).value();
  auto choice = choose_for_error(engine(), *volume, *scene->transfer_function, camera, scene->lights, base, 0.002, options);
  ASSERT_TRUE(choice.ok()) << choice.error().message;
  EXPECT_FALSE(choice->reachable);
  EXPECT_GT(choice->predicted_error, 0.002);
  EXPECT_GT(choice->light_error, 0.002);
  EXPECT_NE(choice->warning.find("light floor"), std::string::npos) << choice->warning;
  EXPECT_EQ(choice->settings.light_buffer_width, 16);
  EXPECT_TRUE(engine().render(*scene->transfer_function, camera, scene->lights, choice->settings).ok());
}

}  // namespace
}  // namespace vkvol
