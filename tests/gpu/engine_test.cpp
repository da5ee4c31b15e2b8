// Engine basics on the default device with validation on: creation, device listing, limits,
// and that every output is finite.
#include <gtest/gtest.h>

#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/engine.h"

namespace vkvol {
namespace {

using test::GpuTest;

TEST(Devices, ListsAtLeastOneDeviceWithAName) {
  auto devices = Engine::list_devices();
  ASSERT_TRUE(devices.ok()) << devices.error().message;
  ASSERT_FALSE(devices->empty());
  for (const auto& d : *devices) {
    EXPECT_FALSE(d.name.empty());
    EXPECT_GT(d.max_image_dimension_3d, 0u);
  }
}

TEST(Devices, UnknownDeviceNameIsAnErrorNamingTheDevices) {
  EngineOptions options;
  options.device = "no-such-device-xyz";
  auto engine = Engine::create(options);
  ASSERT_FALSE(engine.ok());
  EXPECT_EQ(engine.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(engine.error().message.find("no-such-device-xyz"), std::string::npos);
}

class EngineTest : public GpuTest {};

TEST_F(EngineTest, RenderBeforeSetVolumeIsAnError) {
  auto fresh = Engine::create({});
  ASSERT_TRUE(fresh.ok()) << fresh.error().message;
  auto image = fresh->render(test::normalized_ramp_tf(1), Camera{}, RenderSettings{});
  ASSERT_FALSE(image.ok());
  EXPECT_EQ(image.error().code, ErrorCode::InvalidArgument);
}

TEST_F(EngineTest, VolumeOverThe3DImageLimitNamesTheLimit) {
  const std::uint32_t limit = engine().device().max_image_dimension_3d;
  auto volume = Volume::create({int(limit) + 1, 1, 1}, VoxelType::UInt8);
  ASSERT_TRUE(volume.ok());
  auto uploaded = engine().set_volume(*volume);
  ASSERT_FALSE(uploaded.ok());
  EXPECT_EQ(uploaded.error().code, ErrorCode::DeviceLimit);
  EXPECT_NE(uploaded.error().message.find(std::to_string(limit)), std::string::npos) << uploaded.error().message;
  EXPECT_NE(uploaded.error().message.find(std::to_string(limit + 1)), std::string::npos) << uploaded.error().message;
}

TEST_F(EngineTest, InvalidSettingsAreRejectedBeforeAnyWork) {
  auto volume = Volume::create({4, 4, 4}, VoxelType::UInt8);
  ASSERT_TRUE(volume.ok());
  ASSERT_TRUE(engine().set_volume(*volume).ok());
  RenderSettings settings;
  settings.slices = 0;
  auto image = engine().render(test::normalized_ramp_tf(1), Camera{}, settings);
  ASSERT_FALSE(image.ok());
  EXPECT_EQ(image.error().code, ErrorCode::InvalidArgument);
}

// Command-buffer replay: the third identical frame on submits the recorded commands again; the
// images match bit for bit and any change of input records afresh.
TEST_F(EngineTest, IdenticalFramesReplayTheRecordedCommands) {
  const Volume volume = test::smooth_blobs(24);
  ASSERT_TRUE(engine().set_volume(volume).ok());
  for (Technique technique : {Technique::ViewAligned, Technique::HalfAngle, Technique::Translucent}) {
    SCOPED_TRACE(to_string(technique));
    RenderSettings s;
    s.technique = technique;
    s.width = s.height = 40;
    s.slices = 48;
    Camera camera = Camera::fit(volume.bounds(), {0.2, -0.3, -1.0}, Projection::Perspective, 1.0);
    Light light;
    light.direction = {0.5, -0.8, -0.3};
    TransferFunction tf = test::ramp_tf();
    tf.indirect.blur_angle_deg = technique == Technique::Translucent ? 10.0 : 0.0;  // keeps the translucent path
    std::vector<bool> replayed;
    std::vector<Image> images;
    for (int i = 0; i < 4; ++i) {
      RenderStats st;
      auto image = engine().render(tf, camera, {&light, 1}, s, &st);
      ASSERT_TRUE(image.ok()) << image.error().message;
      replayed.push_back(st.replayed);
      images.push_back(*image);
      EXPECT_GT(st.slices, 0);
    }
    EXPECT_EQ(replayed, (std::vector<bool>{false, false, true, true}));
    for (const Image& image : images) EXPECT_EQ(image.rgba, images[0].rgba);

    // Any input change records again.
    camera.position.x += 1e-3;
    RenderStats st;
    ASSERT_TRUE(engine().render(tf, camera, {&light, 1}, s, &st).ok());
    EXPECT_FALSE(st.replayed);
    light.intensity *= 2.0;
    ASSERT_TRUE(engine().render(tf, camera, {&light, 1}, s, &st).ok());
    EXPECT_FALSE(st.replayed);

    // Off: never replays.
    EngineTuning tuning;
    tuning.replay = false;
    set_tuning(engine(), tuning);
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(engine().render(tf, camera, {&light, 1}, s, &st).ok());
      EXPECT_FALSE(st.replayed);
    }
    set_tuning(engine(), EngineTuning{});
  }
}

TEST_F(EngineTest, ReplayStopsAfterWorkThatMovesTheFramesImages) {
  const Volume volume = test::smooth_blobs(20);
  ASSERT_TRUE(engine().set_volume(volume).ok());
  RenderSettings s;
  s.technique = Technique::Translucent;
  s.width = s.height = 32;
  s.slices = 32;
  const Camera camera = Camera::fit(volume.bounds(), {0.2, -0.3, -1.0}, Projection::Perspective, 1.0);
  const Light light;
  TransferFunction tf = test::ramp_tf();
  tf.indirect.blur_angle_deg = 10.0;
  RenderStats st;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(engine().render(tf, camera, {&light, 1}, s, &st).ok());
  EXPECT_TRUE(st.replayed);
  ASSERT_TRUE(read_light_buffer(engine()).ok());
  ASSERT_TRUE(engine().render(tf, camera, {&light, 1}, s, &st).ok());
  EXPECT_FALSE(st.replayed);
  ASSERT_TRUE(render_probe(engine(), ProbeShader::Trivial, camera, s).ok());
  ASSERT_TRUE(engine().render(tf, camera, {&light, 1}, s, &st).ok());
  EXPECT_FALSE(st.replayed);
  ASSERT_TRUE(engine().set_volume(volume).ok());
  ASSERT_TRUE(engine().render(tf, camera, {&light, 1}, s, &st).ok());
  EXPECT_FALSE(st.replayed);
}

}  // namespace
}  // namespace vkvol
