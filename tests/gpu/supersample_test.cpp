// Pixel supersampling: n×n rendered pixels averaged per output pixel, on the GPU and in the CPU
// reference alike, and refused where it cannot apply.
#include <gtest/gtest.h>

#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/reference.h"
#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

using test::GpuTest;

class Supersample : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    volume_ = make_demo_volume("demo:shell?n=48").value();
    ASSERT_TRUE(engine().set_volume(volume_).ok());
    // A thin shell with a sharp edge in its transfer function: what aliases at a coarse pixel.
    tf_.normalized = true;
    tf_.reference_length = 0.02;
    tf_.points = {{0.0, {0.9, 0.6, 0.3}, 0.0}, {0.45, {0.9, 0.6, 0.3}, 0.0}, {0.5, {0.95, 0.7, 0.4}, 0.6},
                  {1.0, {0.95, 0.7, 0.4}, 0.6}};
    camera_ = Camera::fit(volume_.bounds(), {-0.3, -0.4, -1.0}, Projection::Perspective, 1.0);
    light_.direction = glm::normalize(glm::dvec3(0.5, -1.0, -0.2));
    light_.intensity = 10.0;
    settings_.width = settings_.height = 24;
    settings_.slices = 192;
    settings_.precision = Precision::Float32;
    settings_.background = {0, 0, 0, 0};
    settings_.light_buffer_width = settings_.light_buffer_height = 96;
  }
  Image render(const RenderSettings& s) {
    auto image = engine().render(tf_, camera_, {&light_, 1}, s);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(s.width, s.height);
  }

  Volume volume_;
  TransferFunction tf_;
  Camera camera_;
  Light light_;
  RenderSettings settings_;
};

// Supersampled n× is the n× larger render, box-filtered: the same frame, averaged on readback.
TEST_F(Supersample, EqualsTheLargerRenderBoxFiltered) {
  for (Technique technique : {Technique::ViewAligned, Technique::HalfAngle}) {
    RenderSettings s = settings_;
    s.technique = technique;
    s.supersample = 3;
    const Image supersampled = render(s);
    ASSERT_EQ(supersampled.width, 24);
    s.supersample = 1;
    s.width = s.height = 72;
    const Image large = box_filtered(render(s), 3);
    const double err = compare_images(supersampled, large).relative_rmse;
    std::printf("%s: supersampled 3x vs the 72^2 render box-filtered: %.3e\n", to_string(technique), err);
    EXPECT_LT(err, 1e-6);
  }
}

// Against the reference that averages each pixel's area the same way, supersampling removes most
// of the aliasing of the shell's sharp edge; the reference's own supersampling is its mean of
// centres (checked against its larger image box-filtered).
TEST_F(Supersample, ThinShellAliasesLessAgainstTheAreaAveragedReference) {
  RenderSettings s = settings_;
  s.technique = Technique::HalfAngle;
  ReferenceOptions options;
  options.step_world = 0.004;
  options.light_rays = 160;
  s.supersample = 4;
  auto area_ref = render_reference(volume_, tf_, camera_, {&light_, 1}, s, options);
  ASSERT_TRUE(area_ref.ok()) << area_ref.error().message;
  const Image supersampled = render(s);
  s.supersample = 1;
  const Image plain = render(s);
  const double err_plain = compare_images(plain, *area_ref).relative_rmse;
  const double err_supersampled = compare_images(supersampled, *area_ref).relative_rmse;
  std::printf("thin shell at 24^2 against the 4x4-averaged reference: 1x %.3e, 4x %.3e\n", err_plain, err_supersampled);
  EXPECT_LT(err_supersampled, 0.5 * err_plain);

  s.width = s.height = 96;
  auto large_ref = render_reference(volume_, tf_, camera_, {&light_, 1}, s, options);
  ASSERT_TRUE(large_ref.ok()) << large_ref.error().message;
  EXPECT_LT(compare_images(*area_ref, box_filtered(*large_ref, 4)).relative_rmse, 1e-6);
}

TEST_F(Supersample, OutOfRangeIsRefused) {
  for (int n : {0, -1, RenderSettings::kMaxSupersample + 1}) {
    RenderSettings s = settings_;
    s.supersample = n;
    auto image = engine().render(tf_, camera_, {&light_, 1}, s);
    ASSERT_FALSE(image.ok()) << n;
    EXPECT_EQ(image.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(image.error().message.find("supersample"), std::string::npos) << image.error().message;
  }
  RenderSettings s = settings_;
  s.width = 4096;
  s.supersample = 8;  // 32768 a side
  auto image = engine().render(tf_, camera_, {&light_, 1}, s);
  ASSERT_FALSE(image.ok());
  EXPECT_NE(image.error().message.find("supersampled image"), std::string::npos) << image.error().message;
}

}  // namespace
}  // namespace vkvol
