// Engine basics on the default device with validation on: creation, device listing, limits,
// and that every output is finite.
#include <gtest/gtest.h>

#include "test_support.h"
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
  auto image = fresh->render(TransferFunction::default_for(0, 1, 1), Camera{}, RenderSettings{});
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
  auto image = engine().render(TransferFunction::default_for(0, 1, 1), Camera{}, settings);
  ASSERT_FALSE(image.ok());
  EXPECT_EQ(image.error().code, ErrorCode::InvalidArgument);
}

}  // namespace
}  // namespace vkvol
