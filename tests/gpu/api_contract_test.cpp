// The engine through its public API with inputs an application may get wrong: each is an Error
// naming the problem, never a crash, and a refused volume keeps the one that was there.
#include <gtest/gtest.h>

#include "test_support.h"
#include "test_volumes.h"

namespace vkvol {
namespace {

using test::GpuTest;

class ApiContract : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    volume_ = test::smooth_blobs(16);
    ASSERT_TRUE(engine().set_volume(volume_).ok());
    settings_.width = settings_.height = 24;
    settings_.slices = 16;
    camera_ = Camera::fit(volume_.bounds(), {0.0, -0.3, -1.0}, Projection::Perspective, 1.0);
  }
  Image render() {
    auto image = engine().render(test::ramp_tf(), camera_, settings_);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(1, 1);
  }
  Volume volume_;
  RenderSettings settings_;
  Camera camera_;
};

TEST_F(ApiContract, RefusedVolumesKeepTheCurrentOne) {
  const Image before = render();
  const auto empty = engine().set_volume(Volume{});
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(empty.error().message.find("no voxels"), std::string::npos) << empty.error().message;
  const int over = int(engine().device().max_image_dimension_3d) + 1;
  auto wide = Volume::create({over, 1, 1}, VoxelType::UInt8);
  ASSERT_TRUE(wide.ok());
  const auto too_wide = engine().set_volume(*wide);
  ASSERT_FALSE(too_wide.ok());
  EXPECT_EQ(too_wide.error().code, ErrorCode::DeviceLimit);
  EXPECT_EQ(compare_images(render(), before).rmse, 0.0) << "the volume set before still renders";
}

TEST_F(ApiContract, AMovedFromEngineReportsInsteadOfCrashing) {
  auto created = Engine::create({});
  ASSERT_TRUE(created.ok()) << created.error().message;
  Engine first = std::move(created).value();
  Engine second = std::move(first);
  const auto r = first.render(test::ramp_tf(), camera_, settings_);  // NOLINT(bugprone-use-after-move): the point
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("moved from"), std::string::npos) << r.error().message;
  EXPECT_FALSE(first.set_volume(volume_).ok());
  EXPECT_FALSE(first.plan(test::ramp_tf(), camera_, {}, settings_).ok());
  EXPECT_EQ(first.device().name, "");
  EXPECT_EQ(first.validation_message_count(), 0u);
  EXPECT_TRUE(second.set_volume(volume_).ok()) << "the engine it moved to works";
}

// Degenerate cameras and lights are errors naming the field (they rendered blank, or crashed).
TEST_F(ApiContract, DegenerateCamerasAndLightsAreErrors) {
  Light light;
  light.intensity = 1.0;
  RenderSettings lit = settings_;
  lit.technique = Technique::HalfAngle;
  auto expect_error = [&](const Camera& c, const Light& l, const char* field) {
    const auto r = engine().render(test::ramp_tf(), c, {&l, 1}, lit);
    ASSERT_FALSE(r.ok()) << field;
    EXPECT_NE(r.error().message.find(field), std::string::npos) << r.error().message;
  };
  Camera c = camera_;
  c.up = glm::dvec3(0.0);
  expect_error(c, light, "up");
  c = camera_;
  c.position = c.target;
  expect_error(c, light, "position");
  c = camera_;
  c.fov_y_deg = 180.0;
  expect_error(c, light, "fov");
  c = camera_;
  c.fov_y_deg = 0.0;
  expect_error(c, light, "fov");
  c = camera_;
  c.position.y = std::nan("");
  expect_error(c, light, "position");
  c = camera_;
  c.projection = Projection::Orthographic;
  c.ortho_height = 0.0;
  expect_error(c, light, "ortho");
  c = camera_;
  c.near_plane = 5.0, c.far_plane = 1.0;
  expect_error(c, light, "far");
  Light bad = light;
  bad.type = LightType(7);
  expect_error(camera_, bad, "type");
  bad = light;
  bad.color.r = std::nan("");
  expect_error(camera_, bad, "color.r");
}

}  // namespace
}  // namespace vkvol
