// Shared helpers for the hard-case suite: GPU renders through the validated test engine, CPU
// reference renders, and the checks every case makes (finite output, alpha within [0, 1]).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/reference.h"

namespace vkvol::stability {

// Every case prints its measured error with this prefix so the CI log is the results table.
#define VKVOL_MEASURED(...) std::printf("[measured] " __VA_ARGS__)

class StabilityTest : public test::GpuTest {
 public:
  // Uploads and renders; a failure fails the test and returns an empty image of the right size.
  Image gpu(const Volume& volume, const TransferFunction& tf, const Camera& camera, const RenderSettings& settings,
            std::span<const Light> lights = {}) {
    auto uploaded = engine().set_volume(volume);
    EXPECT_TRUE(uploaded.ok()) << uploaded.error().message;
    if (!uploaded.ok()) return Image(settings.width, settings.height);
    auto image = engine().render(tf, camera, lights, settings);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(settings.width, settings.height);
  }
  static Image reference(const Volume& volume, const TransferFunction& tf, const Camera& camera,
                         const RenderSettings& settings, double step, std::span<const Light> lights = {}) {
    ReferenceOptions options;
    options.step_world = step;
    return reference(volume, tf, camera, settings, options, lights);
  }
  static Image reference(const Volume& volume, const TransferFunction& tf, const Camera& camera,
                         const RenderSettings& settings, const ReferenceOptions& options,
                         std::span<const Light> lights = {}) {
    auto image = render_reference(volume, tf, camera, lights, settings, options);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(settings.width, settings.height);
  }
};

// No NaN/Inf, alpha in [0, 1 + slack] and premultiplied colour in [0, alpha·max_color + slack]
// (max_color = infinity: colour unbounded, only its sign checked).
inline void expect_sane(const Image& image, const std::string& what, double slack = 1e-6,
                        double max_color = 1.0) {
  ASSERT_TRUE(image.all_finite()) << what << ": NaN or Inf in the output";
  float max_alpha = 0.0f, min_value = 0.0f;
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    max_alpha = std::max(max_alpha, image.rgba[i + 3]);
    for (int c = 0; c < 4; ++c) min_value = std::min(min_value, image.rgba[i + c]);
    for (int c = 0; c < 3 && std::isfinite(max_color); ++c)
      EXPECT_LE(double(image.rgba[i + c]), double(image.rgba[i + 3]) * max_color + slack) << what << ": colour over alpha";
  }
  EXPECT_LE(double(max_alpha), 1.0 + slack) << what << ": alpha overshoots 1";
  EXPECT_GE(double(min_value), -slack) << what << ": negative output";
}

inline double max_alpha(const Image& image) {
  float m = 0.0f;
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) m = std::max(m, image.rgba[i]);
  return m;
}

// A uniform transfer function: colour `c` and opacity `alpha` per `reference_length` everywhere.
inline TransferFunction uniform_tf(double alpha, double reference_length, glm::dvec3 c = {0.8, 0.5, 0.2}) {
  TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = reference_length;
  tf.points = {{0.0, c, alpha}, {1.0, c, alpha}};
  return tf;
}

// The unit cube [0,1]^3 of constant material, n^3 samples.
inline Volume unit_cube(int n = 8, double value = 0.5) {
  return test::constant_volume({n, n, n}, value, glm::dvec3(1.0 / (n - 1)));
}

// Orthographic camera looking along `dir` at the centre of `box`, fitted.
inline Camera ortho_view(const Box& box, glm::dvec3 dir) {
  return Camera::fit(box, dir, Projection::Orthographic, 1.0);
}

inline RenderSettings small_settings(int size = 32, int slices = 256, Precision p = Precision::Float32) {
  RenderSettings s;
  s.width = s.height = size;
  s.slices = slices;
  s.precision = p;
  s.background = {0, 0, 0, 0};
  return s;
}

}  // namespace vkvol::stability
