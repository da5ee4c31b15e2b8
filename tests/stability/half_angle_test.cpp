// Half-angle lighting in its hard cases: light grazing the slice plane, exactly along ±view,
// either side of the 90° flip, a point light inside the volume and HDR intensities.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "stability_support.h"

namespace vkvol::stability {
namespace {

constexpr double kFourPi = 4.0 * 3.14159265358979323846;

Light directional(glm::dvec3 dir, double intensity = kFourPi) {
  Light l;
  l.direction = glm::normalize(dir);
  l.intensity = intensity;
  return l;
}

struct LitCase {
  const char* name;
  Light light;
};

class HalfAngleStability : public StabilityTest {
 protected:
  // Renders `light` with half-angle slicing and returns the image; checks it is finite,
  // non-negative, alpha <= 1, and within `bound` relative RMSE of the reference.
  Image lit(const Light& light, const char* name, double bound) {
    const Light lights[1] = {light};
    RenderSettings settings = small_settings(24, 256);
    settings.technique = Technique::HalfAngle;
    const Image image = gpu(volume_, tf_, camera_, settings, lights);
    // Lit colour is bounded by alpha times the irradiance: the intensity for a directional light;
    // unbounded near a point light (1/r²), where only alpha and sign are checked.
    const double max_color = light.type == LightType::Point ? std::numeric_limits<double>::infinity()
                                                               : std::max(1.0, light.intensity);
    expect_sane(image, name, 1e-6, max_color);
    // The light's table at a quarter voxel and its minimum 192² rays: 1.2e-5 from one at the eye
    // step with the 453² rays a point light inside asks for, a tenth of the time.
    ReferenceOptions options;
    options.step_world = 0.004;
    options.light_step_world = 0.25 * volume_.spacing().x;
    options.light_rays = 192;
    const Image ref = reference(volume_, tf_, camera_, settings, options, lights);
    const double err = compare_images(image, ref).relative_rmse;
    VKVOL_MEASURED("half-angle, %s: relative RMSE %.3e (bound %.2g)\n", name, err, bound);
    EXPECT_LT(err, bound) << name;
    return image;
  }

  const Volume volume_ = test::smooth_blobs(24);
  const TransferFunction tf_ = test::ramp_tf(0.3, 0.05);
  const Camera camera_ = Camera::fit(volume_.bounds(), {0, 0, -1}, Projection::Perspective, 1.0);
};

// Light in the slice plane (half vector degenerate), along +view and −view.
TEST_F(HalfAngleStability, LightParallelToSlicesAndAlongView) {
  lit(directional({1, 0, 0}), "light parallel to the slices", 0.1);
  lit(directional({0, 0, -1}), "light along +view", 0.1);
  lit(directional({0, 0, 1}), "light along -view", 0.1);
}

// Either side of 90° between light and view the slicing axis flips (half vector of view or of
// −view); the images on the two sides must agree, not jump.
TEST_F(HalfAngleStability, HalfAngleFlipAt90) {
  const Image before = lit(directional({1, 0, -1e-3}), "89.94 deg", 0.1);
  const Image after = lit(directional({1, 0, 1e-3}), "90.06 deg", 0.1);
  const double jump = compare_images(after, before).relative_rmse;
  VKVOL_MEASURED("half-angle flip at 90 deg: relative RMSE between the sides %.3e (bound 5e-2)\n", jump);
  EXPECT_LT(jump, 5e-2);
}

// A point light at the centre of the volume.
TEST_F(HalfAngleStability, PointLightInsideTheVolume) {
  Light point;
  point.type = LightType::Point;
  point.position = {0.05, -0.05, 0.0};
  point.intensity = 1.0;
  lit(point, "point light inside", 0.15);
}

// HDR: intensities 1e-3 and 1e4 give the same image up to scale (in 32F), finite throughout.
TEST_F(HalfAngleStability, HdrIntensities1em3To1e4) {
  const Image dim = lit(directional({0.3, -1, -0.2}, 1e-3), "intensity 1e-3", 0.1);
  const Image bright = lit(directional({0.3, -1, -0.2}, 1e4), "intensity 1e4", 0.1);
  Image scaled = dim;
  for (std::size_t i = 0; i < scaled.rgba.size(); ++i)
    if (i % 4 != 3) scaled.rgba[i] *= 1e7f;
  const double err = compare_images(scaled, bright).relative_rmse;
  VKVOL_MEASURED("half-angle HDR: 1e-3 image x 1e7 vs 1e4 image, relative RMSE %.3e (bound 1e-3)\n", err);
  EXPECT_LT(err, 1e-3);
}

}  // namespace
}  // namespace vkvol::stability
