// Rendering into the application's memory: float and 8-bit sRGB pixels at the caller's row
// stride, the same pixels Engine::render returns, and nothing written when the call fails.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "test_support.h"
#include "test_volumes.h"

namespace vkvol {
namespace {

using test::GpuTest;

class PixelBuffers : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    volume_ = test::smooth_blobs(24);
    ASSERT_TRUE(engine().set_volume(volume_).ok());
    settings_.width = 40;
    settings_.height = 30;
    settings_.slices = 32;
    settings_.technique = Technique::HalfAngle;
    settings_.background = {0.2, 0.3, 0.4, 0.5};
    camera_ = Camera::fit(volume_.bounds(), {0.2, -0.3, -1.0}, Projection::Perspective, 40.0 / 30.0);
    light_ = camera_key_light();
  }
  Image render_image() {
    auto image = engine().render(test::ramp_tf(0.5, 0.1), camera_, {&light_, 1}, settings_);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(1, 1);
  }
  Result<void> render_into(const PixelBuffer& out) {
    return engine().render(test::ramp_tf(0.5, 0.1), camera_, {&light_, 1}, settings_, out);
  }
  Volume volume_;
  RenderSettings settings_;
  Camera camera_;
  Light light_;
};

constexpr std::byte kSentinel{0xA5};

TEST_F(PixelBuffers, FloatPixelsAtAPaddedStrideEqualTheImage) {
  const Image image = render_image();
  const std::size_t row = 40 * 16, stride = row + 24;
  std::vector<std::byte> memory(stride * 30, kSentinel);
  const auto r = render_into({memory.data(), PixelFormat::RgbaFloat32, 40, 30, stride});
  ASSERT_TRUE(r.ok()) << r.error().message;
  for (int y = 0; y < 30; ++y) {
    EXPECT_EQ(std::memcmp(memory.data() + y * stride, image.rgba.data() + std::size_t(y) * 40 * 4, row), 0) << "row " << y;
    for (std::size_t b = row; b < stride; ++b) ASSERT_EQ(memory[y * stride + b], kSentinel) << "padding of row " << y;
  }
}

TEST_F(PixelBuffers, Srgb8PixelsAreThePngEncodingOfTheImage) {
  const Image image = render_image();
  std::vector<std::uint8_t> got(40 * 30 * 4), expected(40 * 30 * 4);
  const auto r = render_into({got.data(), PixelFormat::Rgba8Srgb, 40, 30, 0});
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(copy_pixels(image, {expected.data(), PixelFormat::Rgba8Srgb, 40, 30, 0}).ok());
  EXPECT_EQ(got, expected);
  // And that encoding is IEC 61966-2-1 sRGB of the straight colour, checked here independently.
  auto srgb = [](double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; };
  int checked = 0;
  for (int y = 0; y < 30; y += 7)
    for (int x = 0; x < 40; x += 9) {
      const glm::vec4 p = image.pixel(x, y);
      const std::uint8_t* q = &got[(std::size_t(y) * 40 + x) * 4];
      ASSERT_GT(p.a, 0.0f);  // the background is half opaque everywhere
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(double(q[c]), 255.0 * srgb(std::clamp(double(p[c]) / double(p.a), 0.0, 1.0)), 0.5 + 1e-6) << x << "," << y;
      EXPECT_NEAR(double(q[3]), 255.0 * double(p.a), 0.5 + 1e-6);
      ++checked;
    }
  EXPECT_GT(checked, 20);
}

TEST_F(PixelBuffers, RefusedBuffersAreLeftUntouched) {
  std::vector<std::byte> memory(64 * 64 * 16, kSentinel);
  auto refused = [&](const PixelBuffer& b, const char* words) {
    const auto r = render_into(b);
    ASSERT_FALSE(r.ok()) << words;
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
    for (std::byte v : memory) ASSERT_EQ(v, kSentinel);
  };
  refused({memory.data(), PixelFormat::RgbaFloat32, 30, 40, 0}, "settings ask for 40x30");
  refused({nullptr, PixelFormat::RgbaFloat32, 40, 30, 0}, "data is null");
  refused({memory.data(), PixelFormat::RgbaFloat32, 40, 30, 40 * 16 - 1}, "row_stride_bytes");
  refused({memory.data(), PixelFormat(9), 40, 30, 0}, "not a PixelFormat");
  // A frame the engine refuses (a degenerate camera) writes nothing either.
  camera_.up = glm::dvec3(0.0);
  refused({memory.data(), PixelFormat::RgbaFloat32, 40, 30, 0}, "up");
}

}  // namespace
}  // namespace vkvol
