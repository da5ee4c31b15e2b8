// Translucency in half-angle's hard cases: light grazing the slice planes, along ±view, either
// side of the 90° flip and a point light inside the volume. Its light pass finds each texel's
// ray-plane crossing itself (half-angle rasterises the slice polygons instead), so reduced to
// shadows (τ_i = τ, no blur) it must give half-angle's image in every one of them; with blur and a
// chromatic transport it must stay finite and keep its light within the incident light, and the
// physical model must stay finite and non-negative.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "scene/diffusion.h"
#include "stability_support.h"
#include "vkvol/diagnostics.h"

namespace vkvol::stability {
namespace {

constexpr double kFourPi = 4.0 * 3.14159265358979323846;

Light directional(glm::dvec3 dir) {
  Light l;
  l.direction = glm::normalize(dir);
  l.intensity = kFourPi;
  return l;
}

Light point_inside() {
  Light l;
  l.type = LightType::Point;
  l.position = {0.05, -0.05, 0.0};
  l.intensity = 1.0;
  return l;
}

class TranslucentStability : public StabilityTest {
 protected:
  void SetUp() override {
    StabilityTest::SetUp();
    ASSERT_TRUE(engine().set_volume(volume_).ok());
    // The render plan would draw the reduced model as half-angle outright; the full light pass
    // is what is under test.
    EngineTuning full = tuning(engine());
    full.prune = false;
    set_tuning(engine(), full);
  }

  Image render(const TransferFunction& tf, const Light& light, Technique technique) {
    RenderSettings settings = small_settings(24, 256);
    settings.technique = technique;
    auto image = engine().render(tf, camera_, {&light, 1}, settings);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(settings.width, settings.height);
  }

  // Reduced to shadows, translucency against half-angle; returns the full model's image.
  Image check(const Light& light, const char* name) {
    TransferFunction shadows_only = tf_;
    for (auto& p : shadows_only.points) p.transport = glm::dvec3(1.0 - p.alpha);  // τ_i = τ
    const Image translucent = render(shadows_only, light, Technique::Translucent);
    const Image half_angle = render(shadows_only, light, Technique::HalfAngle);
    const double err = compare_images(translucent, half_angle).relative_rmse;
    VKVOL_MEASURED("translucent reduced to shadows vs half-angle, %s: relative RMSE %.3e (bound 2e-3)\n", name, err);
    EXPECT_LT(err, 2e-3) << name;

    TransferFunction wax = tf_;
    for (auto& p : wax.points) p.transport = glm::dvec3(1.0 - 0.3 * p.alpha, 1.0 - 0.6 * p.alpha, 1.0 - p.alpha);
    wax.indirect.blur_angle_deg = 30.0;
    wax.indirect.blur_reference_distance = 0.2;
    const Image image = render(wax, light, Technique::Translucent);
    const bool point = light.type == LightType::Point;
    expect_sane(image, name, 1e-6, point ? std::numeric_limits<double>::infinity() : kFourPi);
    auto buffer = read_light_buffer(engine());
    EXPECT_TRUE(buffer.ok()) << name;
    if (buffer.ok()) {
      const auto [lo, hi] = std::minmax_element(buffer->rgba.begin(), buffer->rgba.end());
      EXPECT_GE(*lo, 0.0f) << name;
      EXPECT_LE(*hi, 1.0f) << name;
    }
    // The physical model: its fluence may exceed the incident light, but not the model's bound.
    // Each step adds at most S·(T_d − T_d') and the blur and the decays never raise the maximum,
    // so φ_m ≤ S_max·(1 − T_d) ≤ S_max, the largest source gain over the table (docs/MODEL.md).
    // A dense, conservative medium, so the fluence climbs towards its bound.
    TransferFunction physical = tf_;
    physical.indirect.model = IndirectModel::Physical;
    for (auto& p : physical.points) p.color = glm::dvec3(1.0), p.alpha = std::min(1.0, 3.0 * p.alpha);
    expect_sane(render(physical, light, Technique::Translucent), std::string(name) + ", physical", 1e-6,
                std::numeric_limits<double>::infinity());
    double bound = 0.0;
    for (const glm::vec4& e : physical.bake(volume_.value_min(), volume_.value_max()).entries) {
      const glm::dvec3 gain = diffusion::source_gain(glm::dvec3(e), 0.0);
      bound = std::max({bound, gain.r, gain.g, gain.b});
    }
    auto fluence = read_light_buffer(engine());
    EXPECT_TRUE(fluence.ok()) << name;
    if (fluence.ok()) {
      float highest = 0.0f;
      bool sane = true;
      for (std::size_t i = 0; i < fluence->rgba.size(); ++i) {
        const float v = fluence->rgba[i];
        sane = sane && std::isfinite(v) && v >= 0.0f;
        if (i % 4 != 3) highest = std::max(highest, v);
      }
      EXPECT_TRUE(sane) << name << ", physical: a NaN, Inf or negative light buffer value";
      VKVOL_MEASURED("physical fluence, %s: largest %.4f, bound %.4f\n", name, double(highest), bound);
      EXPECT_LE(highest, bound * (1.0 + 1e-5)) << name;
    }
    return image;
  }

  const Volume volume_ = test::smooth_blobs(24);
  const TransferFunction tf_ = test::ramp_tf(0.3, 0.05);
  const Camera camera_ = Camera::fit(volume_.bounds(), {0, 0, -1}, Projection::Perspective, 1.0);
};

TEST_F(TranslucentStability, LightParallelToSlicesAndAlongView) {
  check(directional({1, 0, 0}), "light parallel to the slices");
  check(directional({0, 0, -1}), "light along +view");
  check(directional({0, 0, 1}), "light along -view");
}

TEST_F(TranslucentStability, HalfAngleFlipAt90) {
  const Image before = check(directional({1, 0, -1e-3}), "89.94 deg");
  const Image after = check(directional({1, 0, 1e-3}), "90.06 deg");
  const double jump = compare_images(after, before).relative_rmse;
  VKVOL_MEASURED("translucent flip at 90 deg: relative RMSE between the sides %.3e (bound 5e-2)\n", jump);
  EXPECT_LT(jump, 5e-2);
}

TEST_F(TranslucentStability, PointLightInsideTheVolume) { check(point_inside(), "point light inside"); }

}  // namespace
}  // namespace vkvol::stability
