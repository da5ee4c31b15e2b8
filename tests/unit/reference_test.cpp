#include <gtest/gtest.h>

#include <cmath>

#include "reference/reference_renderer.h"
#include "vkvol/reference.h"

namespace vkvol {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Box [0,1.5]² × [0,2]; the value ramps along x only so the data range is not degenerate.
Volume ramp_x_volume() {
  Volume v = Volume::create({4, 4, 5}, VoxelType::Float32, glm::dvec3(0.5)).value();
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) v.set_value(i, j, k, i);
  return v;
}

// Constant colour c and extinction σ = 0.5 over the whole data range [0, 3]. α0 is chosen so
// that σ = −ln(1 − α0)/Δ0 is exactly 0.5, which the float table then stores without rounding.
constexpr double kSigma = 0.5, kDelta0 = 0.8;
const glm::dvec3 kColor{0.25, 0.5, 0.75};
TransferFunction constant_tf() {
  TransferFunction tf;
  tf.reference_length = kDelta0;
  const double alpha0 = -std::expm1(-kSigma * kDelta0);
  tf.points = {{0.0, kColor, alpha0}, {3.0, kColor, alpha0}};
  return tf;
}

// Orthographic, looking along +z through the box centre; the box covers the middle half of the
// picture (pixels whose centre has |ndc| < 0.5 on both axes).
Camera ortho_along_z() {
  Camera cam;
  cam.projection = Projection::Orthographic;
  cam.position = {0.75, 0.75, -3.0};
  cam.target = {0.75, 0.75, 0.0};
  cam.ortho_height = 3.0;
  return cam;
}

RenderSettings small_settings(glm::dvec4 background = {0, 0, 0, 0}) {
  RenderSettings s;
  s.width = s.height = 32;
  s.background = background;
  return s;
}

bool covered(int x, int y, int n) {
  const double nx = (x + 0.5) / n * 2 - 1, ny = (y + 0.5) / n * 2 - 1;
  return std::abs(nx) < 0.5 && std::abs(ny) < 0.5;
}

TEST(Reference, ConstantSlabMatchesOpacityCorrection) {
  const Volume vol = ramp_x_volume();
  const double length = 2.0;
  // α = 1 − (1 − α0)^(L/Δ0), colour c·α, over a black transparent background.
  const double alpha0 = -std::expm1(-kSigma * kDelta0);
  const double expect_alpha = 1.0 - std::pow(1.0 - alpha0, length / kDelta0);
  for (double step : {0.1, 0.07, 0.5}) {  // 0.07 and 0.5 end in a partial step
    ReferenceOptions opt;
    opt.step_world = step;
    const auto img = reference::render_reference_double(vol, constant_tf(), ortho_along_z(),
                                                        small_settings(), opt);
    ASSERT_TRUE(img.ok()) << img.error().message;
    int hits = 0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        if (!covered(x, y, 32)) continue;
        const glm::dvec4 p = img->at(x, y);
        EXPECT_NEAR(p.a, expect_alpha, 1e-9) << "step " << step;
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], kColor[c] * expect_alpha, 1e-9);
        ++hits;
      }
    EXPECT_EQ(hits, 16 * 16);
  }
}

TEST(Reference, BackgroundCompositedAndMissesExact) {
  const glm::dvec4 bg{0.2, 0.4, 0.6, 0.5};
  const Volume vol = ramp_x_volume();
  ReferenceOptions opt;
  opt.step_world = 0.1;
  const auto d = reference::render_reference_double(vol, constant_tf(), ortho_along_z(),
                                                    small_settings(bg), opt);
  const auto f = render_reference(vol, constant_tf(), ortho_along_z(), small_settings(bg), opt);
  ASSERT_TRUE(d.ok() && f.ok());
  const double a = -std::expm1(-kSigma * 2.0);
  const glm::vec4 miss(glm::vec3(glm::dvec3(bg) * bg.a), float(bg.a));
  int misses = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      if (covered(x, y, 32)) {
        const glm::dvec4 p = d->at(x, y);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], kColor[c] * a + (1 - a) * bg[c] * bg.a, 1e-9);
        EXPECT_NEAR(p.a, a + (1 - a) * bg.a, 1e-9);
      } else {
        EXPECT_EQ(f->pixel(x, y), miss) << x << "," << y;  // exactly the background
        ++misses;
      }
      // The float image is the double one rounded.
      for (int c = 0; c < 4; ++c) EXPECT_EQ(f->pixel(x, y)[c], float(d->at(x, y)[c]));
    }
  EXPECT_EQ(misses, 32 * 32 - 16 * 16);
}

TEST(Reference, NearAndFarPlanesClipTheRay) {
  // The box spans depth [3, 5]; near 3.5 and far 4.25 leave a path of 0.75.
  Camera cam = ortho_along_z();
  cam.near_plane = 3.5;
  cam.far_plane = 4.25;
  ReferenceOptions opt;
  opt.step_world = 0.1;
  const auto img = reference::render_reference_double(ramp_x_volume(), constant_tf(), cam,
                                                      small_settings(), opt);
  ASSERT_TRUE(img.ok());
  EXPECT_NEAR(img->at(16, 16).a, -std::expm1(-kSigma * 0.75), 1e-9);
}

// Value v = 682·z on a box of depth 1.5 (voxels at z = 0, .5, 1, 1.5 hold 0, 341, 682, 1023),
// constant in x and y.
Volume ramp_z_volume() {
  Volume v = Volume::create({3, 3, 4}, VoxelType::Float32, glm::dvec3(0.5)).value();
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) v.set_value(i, j, k, 341.0 * k);
  return v;
}

// One control point per table entry (the table spans [0, 1023] with 1024 entries, entry i at
// value i), so the table is exactly σ(v) = v/512 and red(v) = v/1024: both exact in float and
// linear in v between entries, hence linear in z.
TransferFunction linear_sigma_tf() {
  TransferFunction tf;
  tf.reference_length = 1.0;
  for (int i = 0; i < 1024; ++i)
    tf.points.push_back({double(i), {i / 1024.0, 0.5, 0.25}, -std::expm1(-i / 512.0)});
  return tf;
}

// Along +z through the ramp: σ(z) = a·z, T(z) = exp(−a z²/2), red(z) = k·z, so
//   α = 1 − exp(−a L²/2),
//   red = k ∫ a z² e^{−a z²/2} dz = k (−L e^{−aL²/2} + √(π/2a) erf(L√(a/2))).
struct RampAnswer {
  double alpha, red;
};
RampAnswer ramp_answer() {
  const double a = 682.0 / 512.0, k = 682.0 / 1024.0, length = 1.5;
  const double t = std::exp(-0.5 * a * length * length);
  const double gauss = std::sqrt(kPi / (2 * a)) * std::erf(length * std::sqrt(a / 2));
  return {1.0 - t, k * (-length * t + gauss)};
}

Camera ortho_through_ramp() {
  Camera cam;
  cam.projection = Projection::Orthographic;
  cam.position = {0.5, 0.5, -2.0};
  cam.target = {0.5, 0.5, 0.0};
  cam.ortho_height = 0.5;  // every pixel inside the box
  return cam;
}

TEST(Reference, LinearExtinctionMatchesAnalyticOpticalDepth) {
  const RampAnswer answer = ramp_answer();
  ReferenceOptions opt;
  opt.step_world = 0.05;
  RenderSettings s = small_settings();
  s.width = s.height = 8;
  const auto img = reference::render_reference_double(ramp_z_volume(), linear_sigma_tf(),
                                                      ortho_through_ramp(), s, opt);
  ASSERT_TRUE(img.ok()) << img.error().message;
  // The midpoint rule integrates a linear σ exactly, so α and the constant channels are exact;
  // red varies along the ray and carries the O(h²) quadrature error (checked below).
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const glm::dvec4 p = img->at(x, y);
      EXPECT_NEAR(p.a, answer.alpha, 1e-9);
      EXPECT_NEAR(p.g, 0.5 * answer.alpha, 1e-9);
      EXPECT_NEAR(p.b, 0.25 * answer.alpha, 1e-9);
      EXPECT_NEAR(p.r, answer.red, 1e-3);
    }
}

TEST(Reference, ErrorFallsSecondOrderWithStep) {
  const RampAnswer answer = ramp_answer();
  RenderSettings s = small_settings();
  s.width = s.height = 2;
  double previous = 0.0;
  for (double step : {0.1, 0.05, 0.025, 0.0125, 0.00625}) {
    ReferenceOptions opt;
    opt.step_world = step;
    const auto img = reference::render_reference_double(ramp_z_volume(), linear_sigma_tf(),
                                                        ortho_through_ramp(), s, opt);
    ASSERT_TRUE(img.ok());
    const double error = std::abs(img->at(0, 0).r - answer.red);
    if (previous > 0.0) {
      // Halving the step divides the error by about 4 (midpoint rule); allow 3.5..4.5.
      EXPECT_GT(previous / error, 3.5) << "step " << step;
      EXPECT_LT(previous / error, 4.5) << "step " << step;
    }
    previous = error;
  }
  EXPECT_LT(previous, 1e-5);
}

// A smooth blob sampled on a 12³ grid of spacing 0.1, seen in perspective.
Volume blob_volume() {
  Volume v = Volume::create({12, 12, 12}, VoxelType::Float32, glm::dvec3(0.1)).value();
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 12; ++i) {
        const glm::dvec3 p = glm::dvec3(i, j, k) / 11.0 - 0.5;
        v.set_value(i, j, k, std::exp(-6.0 * glm::dot(p, p)) + 0.3 * std::sin(4.0 * p.x));
      }
  return v;
}

TransferFunction blob_tf(const Volume& v) {
  TransferFunction tf;
  tf.reference_length = 0.1;
  tf.points = {{v.value_min(), {0.1, 0.2, 0.9}, 0.0}, {v.value_max(), {1.0, 0.6, 0.2}, 0.6}};
  return tf;
}

TEST(Reference, ConvergesAgainstFineStepInPerspective) {
  const Volume vol = blob_volume();
  const TransferFunction tf = blob_tf(vol);
  const Camera cam = Camera::fit(vol.bounds(), {-0.3, -0.4, -1.0}, Projection::Perspective, 1.0);
  RenderSettings s = small_settings({0.1, 0.1, 0.1, 1.0});
  s.width = s.height = 24;
  ReferenceOptions fine;
  fine.step_world = 0.1 / 256;
  const auto truth = render_reference(vol, tf, cam, s, fine);
  ASSERT_TRUE(truth.ok());
  double previous = 0.0;
  for (double step : {0.1 / 2, 0.1 / 4, 0.1 / 8, 0.1 / 16}) {
    ReferenceOptions opt;
    opt.step_world = step;
    const auto img = render_reference(vol, tf, cam, s, opt);
    ASSERT_TRUE(img.ok());
    const double error = compare_images(*img, *truth).rmse;
    // Monotone and at least first order (error ratio ≥ 1.8 per halving).
    if (previous > 0.0) {
      EXPECT_GT(previous / error, 1.8) << "step " << step;
    }
    previous = error;
  }
  EXPECT_GT(previous, 0.0);
  EXPECT_LT(previous, 1e-3);
}

TEST(Reference, PerspectiveEyeInsideVolumeIsFinite) {
  const Volume vol = blob_volume();
  Camera cam;
  cam.position = vol.bounds().center() + glm::dvec3(0.1, -0.05, 0.2);
  cam.target = vol.bounds().center() + glm::dvec3(-0.3, 0.1, -1.0);
  cam.fov_y_deg = 90.0;
  RenderSettings s = small_settings({0.0, 0.0, 0.0, 1.0});
  const auto img = render_reference(vol, blob_tf(vol), cam, s);
  ASSERT_TRUE(img.ok()) << img.error().message;
  EXPECT_TRUE(img->all_finite());
  double min_alpha = 2.0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const glm::vec4 p = img->pixel(x, y);
      EXPECT_GE(p.r, 0.0f);
      EXPECT_LE(p.r, 1.0f);
      min_alpha = std::min(min_alpha, double(p.a));
    }
  EXPECT_EQ(min_alpha, 1.0);  // opaque background: alpha is 1 everywhere
  // Every ray starts inside the volume, so every pixel has some colour from it.
  const auto black = render_reference(vol, blob_tf(vol), cam, small_settings({0, 0, 0, 0}));
  ASSERT_TRUE(black.ok());
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) EXPECT_GT(black->pixel(x, y).a, 0.0f);
}

TEST(Reference, DeterministicAcrossThreadCounts) {
  const Volume vol = blob_volume();
  const Camera cam = Camera::fit(vol.bounds(), {0.5, -0.2, -1.0}, Projection::Perspective, 1.25);
  RenderSettings s = small_settings();
  s.width = 40;
  s.height = 32;
  ReferenceOptions one, many;
  one.threads = 1;
  many.threads = 5;
  const auto a = render_reference(vol, blob_tf(vol), cam, s, one);
  const auto b = render_reference(vol, blob_tf(vol), cam, s, many);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->rgba, b->rgba);
}

TEST(Reference, RejectsBadInputs) {
  const Volume vol = ramp_x_volume();
  const TransferFunction tf = constant_tf();
  ReferenceOptions opt;
  opt.step_world = -0.1;
  EXPECT_EQ(render_reference(vol, tf, ortho_along_z(), small_settings(), opt).error().code,
            ErrorCode::InvalidArgument);
  opt.step_world = NAN;
  EXPECT_FALSE(render_reference(vol, tf, ortho_along_z(), small_settings(), opt).ok());
  opt.step_world = 1e-12;  // ~3e12 steps per ray
  EXPECT_FALSE(render_reference(vol, tf, ortho_along_z(), small_settings(), opt).ok());
  RenderSettings s = small_settings();
  s.width = 0;
  EXPECT_FALSE(render_reference(vol, tf, ortho_along_z(), s).ok());
  EXPECT_FALSE(render_reference(Volume(), tf, ortho_along_z(), small_settings()).ok());
  Camera cam = ortho_along_z();
  cam.target = cam.position;
  EXPECT_FALSE(render_reference(vol, tf, cam, small_settings()).ok());
  cam = ortho_along_z();
  cam.up = {0, 0, 1};  // parallel to the view direction
  EXPECT_FALSE(render_reference(vol, tf, cam, small_settings()).ok());
  TransferFunction bad = tf;
  bad.reference_length = 0.0;
  EXPECT_FALSE(render_reference(vol, bad, ortho_along_z(), small_settings()).ok());
}

}  // namespace
}  // namespace vkvol
