// The multiple-scattering reference against what it must equal: the single-scattering reference
// when paths stop at their first scattering event, and an independent plane-parallel solution of
// the transport equation for a homogeneous slab. Bounds come from the estimated Monte Carlo noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "reference/majorant_grid.h"
#include "reference/phase_function.h"
#include "reference/reference_renderer.h"
#include "test_volumes.h"
#include "vkvol/reference.h"

namespace vkvol {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Relative RMSE over RGB of `image` against `truth`.
double relative_rmse(const Image& image, const reference::DoubleImage& truth) {
  double err = 0.0, sig = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const glm::dvec3 r(truth.at(x, y)), m(image.pixel(x, y));
      err += glm::dot(m - r, m - r);
      sig += glm::dot(r, r);
    }
  return std::sqrt(err / sig);
}

struct LitScene {
  Volume volume = test::smooth_blobs(16);
  TransferFunction tf = test::ramp_tf(0.3, 0.05);
  Camera camera;
  RenderSettings settings;
  LitScene() {
    camera.position = {2.4, 1.6, 3.2};
    camera.target = {0.0, 0.0, 0.0};
    settings.technique = Technique::HalfAngle;
    settings.width = settings.height = 16;
    settings.phase_g = 0.4;
    settings.background = {0.2, 0.3, 0.5, 1.0};
  }
};

// Paths of one scattering event estimate exactly the single-scattering integral the half-angle
// reference marches: the two must differ by the Monte Carlo noise and no more.
void expect_first_order_equals_single_scattering(const LitScene& scene, const Light& light) {
  ReferenceOptions fine;
  fine.light_rays = 256;
  fine.step_world = 0.01;
  const auto ss = reference::render_reference_double(scene.volume, scene.tf, scene.camera, {&light, 1},
                                                     scene.settings, fine);
  ASSERT_TRUE(ss) << ss.error().message;
  MultipleScatteringOptions mc;
  mc.samples_per_pixel = 1024;
  mc.max_depth = 1;
  const auto ms = render_multiple_scattering(scene.volume, scene.tf, scene.camera, {&light, 1}, scene.settings, mc);
  ASSERT_TRUE(ms) << ms.error().message;
  const double error = relative_rmse(ms->image, *ss);
  // The noise estimate has 768 squared terms (16² pixels × RGB): its own spread is a few %.
  EXPECT_GT(ms->relative_noise, 1e-4);
  EXPECT_LT(ms->relative_noise, 0.1);
  EXPECT_LT(error, 1.35 * ms->relative_noise + 1e-3) << "noise " << ms->relative_noise;
  EXPECT_GT(error, 0.7 * ms->relative_noise) << "the noise estimate is too large";
  // A bias hides in the RMSE but not in the sum: Σ(M − R) over its own standard deviation,
  // Σ(A − B)²/4 from the halves.
  double difference = 0.0, variance = 0.0;
  for (int y = 0; y < ms->image.height; ++y)
    for (int x = 0; x < ms->image.width; ++x)
      for (int c = 0; c < 3; ++c) {
        difference += double(ms->image.pixel(x, y)[c]) - ss->at(x, y)[c];
        const double half_gap = double(ms->halves[0].pixel(x, y)[c]) - double(ms->halves[1].pixel(x, y)[c]);
        variance += half_gap * half_gap / 4.0;
      }
  EXPECT_LT(std::abs(difference), 4.0 * std::sqrt(variance));
}

TEST(MultipleScattering, FirstOrderEqualsSingleScatteringForADirectionalLight) {
  LitScene scene;
  Light light;
  light.direction = glm::normalize(glm::dvec3(-0.3, -1.0, -0.4));
  light.intensity = 2.0;
  scene.settings.background = {0.0, 0.0, 0.0, 0.0};  // the image is all scattered light
  expect_first_order_equals_single_scattering(scene, light);
}

TEST(MultipleScattering, FirstOrderEqualsSingleScatteringForAPointLight) {
  LitScene scene;
  Light light;
  light.type = LightType::Point;
  light.position = {0.5, 2.5, 0.8};
  light.intensity = 12.0;
  scene.settings.phase_g = -0.3;
  expect_first_order_equals_single_scattering(scene, light);
}

// ---- A homogeneous slab, solved independently -------------------------------------------------

// Exponential integrals E1 and E2 (x > 0) to ~1e-15: series for small x, continued fraction
// (modified Lentz) otherwise.
double expint1(double x) {
  if (x <= 1.0) {
    double sum = 0.0, term = 1.0;
    for (int k = 1; k < 60; ++k) {
      term *= -x / k;
      sum -= term / k;
    }
    return -0.57721566490153286 - std::log(x) + sum;
  }
  double b = x + 1.0, c = 1e300, d = 1.0 / b, h = d;
  for (int i = 1; i < 200; ++i) {
    const double a = -double(i) * i;
    b += 2.0;
    d = 1.0 / (a * d + b);
    c = b + a / c;
    const double delta = c * d;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return h * std::exp(-x);
}
double expint2(double x) { return x > 0.0 ? std::exp(-x) - x * expint1(x) : 1.0; }

// Plane-parallel transport in a slab of optical thickness tau0 with isotropic scattering of
// albedo a, lit by a collimated beam of irradiance 1 at cos θ0 = mu0 on the top face. The
// source function J (radiance emitted per unit optical depth) obeys
//   J(τ) = a·e^{−τ/μ0}/4π + (a/2)·∫ E1(|τ − τ'|) J(τ') dτ',
// solved on `cells` cells (J constant on each, the kernel integrated exactly over each cell) by
// iterating the series of scattering orders. Returns the diffuse radiance leaving the top face
// along the normal, ∫ J e^{−τ} dτ, and the bottom face, ∫ J e^{−(τ0−τ)} dτ.
struct SlabRadiance {
  double reflected, transmitted;
};
SlabRadiance solve_slab(double tau0, double albedo, double mu0, int cells) {
  const double h = tau0 / cells;
  const auto size = static_cast<std::size_t>(std::max(cells, 1));
  std::vector<double> kernel(size);  // kernel[|i − j|]: (1/2)∫_cell E1 around a centre
  kernel[0] = 1.0 - expint2(0.5 * h);
  for (int k = 1; k < cells; ++k) kernel[k] = 0.5 * (expint2((k - 0.5) * h) - expint2((k + 0.5) * h));
  std::vector<double> first(size), j(size), next(size);
  for (int i = 0; i < cells; ++i) {
    // The cell average of the single-scattering source.
    const double a = i * h, b = a + h;
    first[i] = albedo / (4.0 * kPi) * mu0 * (std::exp(-a / mu0) - std::exp(-b / mu0)) / h;
  }
  j = first;
  for (int iteration = 0; iteration < 2000; ++iteration) {
    double change = 0.0;
    for (int i = 0; i < cells; ++i) {
      double s = 0.0;
      for (int k = 0; k < cells; ++k) s += kernel[std::size_t(std::abs(i - k))] * j[k];
      next[i] = first[i] + albedo * s;
      change = std::max(change, std::abs(next[i] - j[i]));
    }
    j.swap(next);
    if (change < 1e-14) break;
  }
  SlabRadiance out{0.0, 0.0};
  for (int i = 0; i < cells; ++i) {
    const double a = i * h, b = a + h;
    out.reflected += j[i] * (std::exp(-a) - std::exp(-b));
    out.transmitted += j[i] * (std::exp(-(tau0 - b)) - std::exp(-(tau0 - a)));
  }
  return out;
}

TEST(MultipleScattering, SlabSolverConvergesWithItsGrid) {
  const SlabRadiance coarse = solve_slab(2.0, 0.9, 0.7, 200), fine = solve_slab(2.0, 0.9, 0.7, 800);
  EXPECT_NEAR(coarse.reflected, fine.reflected, 2e-4 * fine.reflected);
  EXPECT_NEAR(coarse.transmitted, fine.transmitted, 2e-4 * fine.transmitted);
  // Single scattering alone, in closed form: a/4π · μ0/(1 + μ0) · (1 − e^{−τ0(1 + 1/μ0)}).
  const SlabRadiance single = solve_slab(2.0, 1e-9, 0.7, 400);
  EXPECT_NEAR(single.reflected / 1e-9, 0.7 / 1.7 * (1.0 - std::exp(-2.0 * (1.0 + 1.0 / 0.7))) / (4.0 * kPi), 1e-6);
}

// A slab 40 times wider than thick, seen along its normal near its centre, lit at 40°; albedo
// per channel (0.95, 0.7, 0.3) and optical thickness 2: the reflected radiance is 3.1×, 1.9× and
// 1.25× single scattering's, and the path tracer must match the solver within its noise.
TEST(MultipleScattering, HomogeneousSlabMatchesThePlaneParallelSolution) {
  constexpr double kThickness = 0.5, kWidth = 20.0, kSigma = 4.0;  // τ0 = 2
  const glm::dvec3 albedo(0.95, 0.7, 0.3);
  // 3 × 3 × 2 voxels span the slab; the values ramp so the data range is not degenerate, and the
  // table is constant over it.
  Volume volume = Volume::create({3, 3, 2}, VoxelType::Float32, {kWidth / 2, kWidth / 2, kThickness}).value();
  for (int k = 0; k < 2; ++k)
    for (int jj = 0; jj < 3; ++jj)
      for (int i = 0; i < 3; ++i) volume.set_value(i, jj, k, i);
  volume.update_range();
  TransferFunction tf;
  tf.reference_length = 0.1;
  const double alpha0 = -std::expm1(-kSigma * tf.reference_length);
  tf.points = {{0.0, albedo, alpha0}, {2.0, albedo, alpha0}};

  const double mu0 = std::cos(40.0 * kPi / 180.0);
  Light light;
  light.direction = {std::sqrt(1.0 - mu0 * mu0), 0.0, -mu0};
  RenderSettings settings;
  settings.technique = Technique::HalfAngle;
  settings.width = settings.height = 16;
  settings.background = {0.0, 0.0, 0.0, 0.0};
  MultipleScatteringOptions mc;
  mc.samples_per_pixel = 256;

  const glm::dvec3 centre(kWidth / 2, kWidth / 2, kThickness / 2);
  for (const bool from_above : {true, false}) {
    Camera camera;
    camera.projection = Projection::Orthographic;
    camera.target = centre;
    camera.position = centre + glm::dvec3(0.0, 0.0, from_above ? 5.0 : -5.0);
    camera.up = {0.0, 1.0, 0.0};
    camera.ortho_height = 1.0;
    const auto ms = render_multiple_scattering(volume, tf, camera, {&light, 1}, settings, mc);
    ASSERT_TRUE(ms) << ms.error().message;
    for (int c = 0; c < 3; ++c) {
      const SlabRadiance exact = solve_slab(kSigma * kThickness, albedo[c], mu0, 400);
      const double expected = from_above ? exact.reflected : exact.transmitted;
      // Every pixel estimates the same radiance: the spread over pixels gives the mean's error.
      double sum = 0.0, sum2 = 0.0;
      const int n = ms->image.width * ms->image.height;
      for (int y = 0; y < ms->image.height; ++y)
        for (int x = 0; x < ms->image.width; ++x) {
          const double v = ms->image.pixel(x, y)[c];
          sum += v;
          sum2 += v * v;
        }
      const double mean = sum / n, standard_error = std::sqrt((sum2 / n - mean * mean) / (n - 1));
      EXPECT_NEAR(mean, expected, 3.5 * standard_error + 1e-3 * expected)
          << (from_above ? "reflected" : "transmitted") << ", channel " << c << ", error "
          << standard_error / expected;
      EXPECT_LT(standard_error, 0.01 * expected);
    }
  }
}

// ---- Pieces ------------------------------------------------------------------------------------

// The bricks a ray crosses tile its interval without gaps, and no sample inside one exceeds its
// majorant: otherwise delta tracking would be biased.
TEST(MultipleScattering, MajorantsBoundEverySampleAlongEveryRay) {
  const Volume volume = test::smooth_blobs(40);  // 39 cells: two full bricks and a partial one
  const TransferTable table = test::ramp_tf(0.3, 0.05).bake(volume.value_min(), volume.value_max());
  const reference::MajorantGrid grid = reference::MajorantGrid::build(volume, table);
  EXPECT_GT(grid.largest(), 0.0);
  const Box box = volume.bounds();
  std::uint64_t state = 12345;
  auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) * 0x1.0p-53;
  };
  int samples = 0;
  for (int ray = 0; ray < 300; ++ray) {
    const glm::dvec3 a = box.min + (box.max - box.min) * glm::dvec3(uniform(), uniform(), uniform());
    glm::dvec3 d(uniform() - 0.5, uniform() - 0.5, ray % 7 == 0 ? 0.0 : uniform() - 0.5);  // some along a face
    d = glm::normalize(d);
    double t1 = INFINITY;  // to the box's boundary
    for (int axis = 0; axis < 3; ++axis) {
      if (d[axis] > 0.0) t1 = std::min(t1, (box.max[axis] - a[axis]) / d[axis]);
      if (d[axis] < 0.0) t1 = std::min(t1, (box.min[axis] - a[axis]) / d[axis]);
    }
    double reached = 0.0;
    grid.traverse(a, d, 0.0, t1, [&](double from, double to, double sigma_max) {
      EXPECT_NEAR(from, reached, 1e-12);
      EXPECT_GT(to, from);
      for (int k = 0; k < 8; ++k) {
        const glm::dvec3 p = a + d * (from + (to - from) * (k + 0.5) / 8.0);
        EXPECT_LE(table.lookup(volume.sample_voxel(volume.world_to_voxel(p))).a, sigma_max + 1e-12);
        ++samples;
      }
      reached = to;
      return true;
    });
    EXPECT_NEAR(reached, t1, 1e-12);
  }
  EXPECT_GT(samples, 3000);
}

TEST(MultipleScattering, PhaseSamplesHaveTheMeanCosineG) {
  for (const double g : {-0.7, 0.0, 0.3, 0.9}) {
    const int n = 200000;
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double c = reference::sample_hg_cos(g, (i + 0.5) / n);
      sum += c;
      sum2 += c * c;
    }
    // Stratified, so the mean is far closer than the iid bound; ⟨cos θ⟩ = g defines HG's g.
    EXPECT_NEAR(sum / n, g, 1e-4) << "g " << g;
    // ⟨cos² θ⟩ = (1 + 2g²)/3 for HG.
    EXPECT_NEAR(sum2 / n, (1.0 + 2.0 * g * g) / 3.0, 1e-4) << "g " << g;
  }
  const glm::dvec3 axis = glm::normalize(glm::dvec3(0.3, -0.8, 0.52));
  for (const double c : {-1.0, -0.2, 0.5, 1.0}) EXPECT_NEAR(glm::dot(reference::direction_about(axis, c, 0.37), axis), c, 1e-12);
}

TEST(MultipleScattering, SameImageForAnyThreadCount) {
  LitScene scene;
  scene.settings.width = scene.settings.height = 8;
  Light light;
  MultipleScatteringOptions one, two;
  one.samples_per_pixel = two.samples_per_pixel = 4;
  one.threads = 1;
  two.threads = 2;
  const auto a = render_multiple_scattering(scene.volume, scene.tf, scene.camera, {&light, 1}, scene.settings, one);
  const auto b = render_multiple_scattering(scene.volume, scene.tf, scene.camera, {&light, 1}, scene.settings, two);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->image.rgba, b->image.rgba);
  MultipleScatteringOptions other = one;
  other.seed = 7;
  const auto c = render_multiple_scattering(scene.volume, scene.tf, scene.camera, {&light, 1}, scene.settings, other);
  ASSERT_TRUE(c);
  EXPECT_NE(a->image.rgba, c->image.rgba);
}

TEST(MultipleScattering, RefusesWhatItDoesNotModel) {
  LitScene scene;
  Light light;
  const std::span<const Light> one_light{&light, 1};
  MultipleScatteringOptions options;
  options.samples_per_pixel = 1;
  EXPECT_EQ(render_multiple_scattering(scene.volume, scene.tf, scene.camera, one_light, scene.settings, options)
                .error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(render_multiple_scattering(scene.volume, scene.tf, scene.camera, {}, scene.settings).error().code,
            ErrorCode::InvalidArgument);
  TransferFunction shaded = scene.tf;
  shaded.surface.weight = 0.5;
  EXPECT_EQ(render_multiple_scattering(scene.volume, shaded, scene.camera, one_light, scene.settings).error().code,
            ErrorCode::Unsupported);
}

}  // namespace
}  // namespace vkvol
