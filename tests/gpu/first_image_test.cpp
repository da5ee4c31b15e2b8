// The first command on unseen data: generated volumes that mimic the cases where vkvol's old
// defaults showed fog or nothing, rendered with nothing but the scene defaults (resolve_scene:
// histogram-based transfer function, default view and key light, half-angle at 32f). Each image
// must be "presentable", one measure for all (docs/TESTING.md): covered pixels (alpha > 0.05)
// between 3 % and 85 % of the frame and at most 85 % of the volume box's projected area; covered
// pixels not black (mean sRGB luminance >= 0.1), with contrast (luminance sd >= 0.05) and fewer
// than 5 % saturated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "test_support.h"
#include "vkvol/scene.h"

namespace vkvol {
namespace {

using test::GpuTest;

double srgb(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

// Area in pixels of the convex hull of the box's eight corners on screen.
double projected_box_area(const Box& box, const Camera& camera, int width, int height) {
  const CameraMatrices m = camera_matrices(camera, box, double(width) / height);
  std::vector<glm::dvec2> p;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec4 c = m.view_proj * glm::dvec4(box.corner(i), 1.0);
    p.push_back({(c.x / c.w * 0.5 + 0.5) * width, (c.y / c.w * 0.5 + 0.5) * height});
  }
  std::sort(p.begin(), p.end(), [](auto a, auto b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<glm::dvec2> hull;
  auto cross = [](glm::dvec2 o, glm::dvec2 a, glm::dvec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t start = hull.size();
    for (const glm::dvec2& q : p) {
      while (hull.size() >= start + 2 && cross(hull[hull.size() - 2], hull.back(), q) <= 0) hull.pop_back();
      hull.push_back(q);
    }
    hull.pop_back();
    std::reverse(p.begin(), p.end());
  }
  double area = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const glm::dvec2 a = hull[i], b = hull[(i + 1) % hull.size()];
    area += a.x * b.y - a.y * b.x;
  }
  return 0.5 * std::fabs(area);
}

struct Presentable {
  double covered = 0.0, of_box = 0.0, luminance = 0.0, contrast = 0.0, saturated = 0.0;
};

Presentable measure(const Image& image, double box_area) {
  Presentable r;
  std::vector<double> lum;
  int saturated = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const glm::vec4 p = image.pixel(x, y);
      if (!(p.a > 0.05f)) continue;
      const double l = 0.2126 * srgb(p.r) + 0.7152 * srgb(p.g) + 0.0722 * srgb(p.b);
      lum.push_back(l);
      if (std::max({p.r, p.g, p.b}) >= 1.0f) ++saturated;
    }
  const double n = double(lum.size());
  r.covered = n / double(image.width * image.height);
  r.of_box = box_area > 0.0 ? n / box_area : 1.0;
  if (n > 0.0) {
    double sum = 0.0, sum_sq = 0.0;
    for (double l : lum) sum += l, sum_sq += l * l;
    r.luminance = sum / n;
    r.contrast = std::sqrt(std::max(0.0, sum_sq / n - r.luminance * r.luminance));
    r.saturated = saturated / n;
  }
  return r;
}

// `dims` voxels at `spacing`, value(p) at each with p over [-1, 1]³, plus Gaussian noise of `noise`.
template <class F>
Volume generated(glm::ivec3 dims, VoxelType type, glm::dvec3 spacing, double noise, F value) {
  Volume v = Volume::create(dims, type, spacing).value();
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) {
        const glm::dvec3 p = 2.0 * (glm::dvec3(i, j, k) + 0.5) / glm::dvec3(dims) - 1.0;
        v.set_value(i, j, k, value(p) + noise * gauss(rng));
      }
  v.update_range();
  return v;
}

class FirstImage : public GpuTest {
 protected:
  Presentable render(const char* name, const Volume& volume) {
    Scene scene;
    scene.render.width = scene.render.height = 96;
    scene.render.slices = 128;
    scene.render.background = glm::dvec4(0.0);  // coverage is the volume's alpha alone
    auto resolved = resolve_scene(scene, volume);
    EXPECT_TRUE(resolved.ok()) << name << ": " << resolved.error().message;
    if (!resolved.ok()) return {};
    EXPECT_TRUE(engine().set_volume(volume).ok());
    auto image = engine().render(resolved->tf, resolved->camera, resolved->lights, scene.render);
    EXPECT_TRUE(image.ok()) << name << ": " << image.error().message;
    if (!image.ok()) return {};
    EXPECT_TRUE(image->all_finite());
    const Presentable m =
        measure(*image, projected_box_area(volume.bounds(), resolved->camera, scene.render.width, scene.render.height));
    std::printf("[measured] %-34s covered %5.1f %% (%5.1f %% of the box), luminance %.3f, sd %.3f, saturated %.1f %%; %s\n",
                name, 100 * m.covered, 100 * m.of_box, m.luminance, m.contrast, 100 * m.saturated,
                resolved->tf_source.c_str());
    EXPECT_GE(m.covered, 0.03) << name;
    EXPECT_LE(m.covered, 0.85) << name;
    EXPECT_LE(m.of_box, 0.85) << name;
    EXPECT_GE(m.luminance, 0.1) << name;
    EXPECT_GE(m.contrast, 0.05) << name;
    EXPECT_LT(m.saturated, 0.05) << name;
    return m;
  }
};

// A lumpy blob: the structure, at `level` above the background, with some inner variation.
double blob(glm::dvec3 p) {
  const double r = glm::length(p * glm::dvec3(1.0, 1.2, 0.9));
  return std::clamp((0.6 - r) / 0.1, 0.0, 1.0) * (0.7 + 0.3 * std::sin(6.0 * p.x) * std::cos(5.0 * p.y));
}

TEST_F(FirstImage, BackgroundModeAnywhereInTheRange) {
  const glm::dvec3 unit(2.0 / 47.0);
  // Background at 0 %, 25 % and 50 % of the range (the cryo-EM case: solvent at 0 among negatives).
  render("background at 0 % of the range",
         generated(glm::ivec3(48), VoxelType::Float32, unit, 0.01, [](glm::dvec3 p) { return blob(p); }));
  render("background at 25 % of the range",
         generated(glm::ivec3(48), VoxelType::Float32, unit, 0.05, [](glm::dvec3 p) { return 3.0 * blob(p) - (p.x > 0.9 ? 1.0 : 0.0); }));
  render("background at 50 % of the range",
         generated(glm::ivec3(48), VoxelType::Float32, unit, 0.05, [](glm::dvec3 p) { return 2.0 * blob(p) - (p.x > 0.9 ? 2.0 : 0.0); }));
}

TEST_F(FirstImage, BulkAtATenthOfAnOutlierMaximum) {
  // Bulk water at 1, denser clusters to 3, a few voxels at 11.6 (the simulated density case).
  render("bulk at 1/10 of the maximum", generated(glm::ivec3(48), VoxelType::Float32, glm::dvec3(2.0 / 47.0), 0.03, [](glm::dvec3 p) {
           return 1.0 + 2.0 * blob(p) + (glm::length(p - glm::dvec3(0.8)) < 0.05 ? 10.6 : 0.0);
         }));
}

TEST_F(FirstImage, SignedFloatData) {
  render("signed float", generated(glm::ivec3(48), VoxelType::Float32, glm::dvec3(2.0 / 47.0), 0.1,
                                   [](glm::dvec3 p) { return 4.0 * blob(p) - 2.0 * blob(-glm::dvec3(p.z, p.y, p.x) * 1.3); }));
}

TEST_F(FirstImage, CtHeadWithASupportStructure) {
  // int16 HU: air, a water-like head with a 1000 HU skull, and a foam and plastic head rest below.
  render("CT head with a head rest", generated(glm::ivec3(56), VoxelType::Int16, glm::dvec3(0.9, 0.9, 1.2), 8.0, [](glm::dvec3 p) {
           const double r = glm::length(p * glm::dvec3(1.0, 1.15, 1.0));
           if (r < 0.55) return 40.0;
           if (r < 0.62) return 1000.0;
           if (r < 0.66) return 20.0;  // scalp
           if (p.y < -0.75 && std::fmod(std::fabs(p.x) * 10.0, 1.0) < 0.5) return -100.0;  // striped rest
           return -1000.0;
         }));
}

TEST_F(FirstImage, AnisotropicSpacing) {
  // MRI-like: 0.5 mm in-plane, 3 mm slices, a near-cubic box in millimetres.
  render("anisotropic spacing 0.5 x 0.5 x 3", generated(glm::ivec3(72, 72, 12), VoxelType::UInt16, glm::dvec3(0.5, 0.5, 3.0), 2.0,
                                                        [](glm::dvec3 p) { return 900.0 * blob(p); }));
}

}  // namespace
}  // namespace vkvol
