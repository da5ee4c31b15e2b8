// The single-scattering reference's light table (reference/light_transmittance.h): sparse storage
// that holds what marching to the light gives, a ray spacing that follows the data, and a default
// reference converged on voxel-thin shadows (shadow edges marched, sharp steps split).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "reference/light_transmittance.h"
#include "reference/majorant_grid.h"
#include "test_support.h"
#include "vkvol/reference.h"

namespace vkvol {
namespace {

using reference::MajorantGrid;
using reference::MediumRegion;
using reference::TransmittanceGrid;

// Thin bars (1.5 voxels wide, 6 apart) above a floor, in empty space: the bars' shadows on the
// floor are as sharp as the voxels, the case a coarse light grid blurs.
Volume bars_over_floor(glm::ivec3 dims) {
  Volume v = Volume::create(dims, VoxelType::Float32).value();
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) {
        const bool floor = k >= 2 && k <= 8 && i >= 4 && j >= 4 && i < dims.x - 4 && j < dims.y - 4;
        const bool bar = k >= 14 && k <= 15 && i % 6 == 0 && j >= 8 && j < dims.y - 8;
        v.set_value(i, j, k, bar ? 1.0 : floor ? 0.5 : 0.0);
      }
  v.update_range();
  return v;
}

TransferFunction sharp_tf() {
  TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = 1.0;  // voxels: opacity per voxel
  tf.points = {{0.0, {0, 0, 0}, 0.0}, {0.2, {0, 0, 0}, 0.0}, {0.3, {0.9, 0.8, 0.7}, 0.15},
               {0.7, {0.9, 0.8, 0.7}, 0.15}, {0.8, {1, 1, 1}, 0.9}, {1.0, {1, 1, 1}, 0.9}};
  return tf;
}

Light oblique_light() {
  Light light;
  light.direction = glm::normalize(glm::dvec3(0.45, 0.1, -1.0));
  light.intensity = 3.0;
  return light;
}

// The bars seen from above at an angle, half-angle, in a square image of `side` pixels, lit by
// the oblique light: the CPU reference's scene in the tests below.
struct BarsView {
  Volume volume;
  TransferFunction tf = sharp_tf();
  Camera camera;
  RenderSettings settings;
  Light light = oblique_light();

  Result<Image> render(const ReferenceOptions& options) const {
    return render_reference(volume, tf, camera, {&light, 1}, settings, options);
  }
};

BarsView bars_view(glm::ivec3 dims, int side) {
  BarsView view;
  view.volume = bars_over_floor(dims);
  view.camera = Camera::fit(view.volume.bounds(), {0.2, -0.3, -1.0}, Projection::Orthographic, 1.0);
  view.settings.technique = Technique::HalfAngle;
  view.settings.width = view.settings.height = side;
  return view;
}

// The table must hold what marching to the light gives: against the march at random points, the
// interpolation's mean error falls as the rays refine (a wrong span or offset would not), lookups
// (which march across shadow edges) are several times closer still, and the threads that build
// the table do not change it.
TEST(LightGrid, SparseTableMatchesMarchingToTheLight) {
  const Volume volume = bars_over_floor({64, 64, 24});
  const TransferTable table = sharp_tf().bake(volume.value_min(), volume.value_max());
  const MediumRegion region{volume.bounds(), {}};
  const MajorantGrid majorants = MajorantGrid::build(volume, table);
  const double step = 0.25;
  Light point;
  point.type = LightType::Point;
  point.position = {20.0, 30.0, 60.0};
  for (const Light& light : {oblique_light(), point}) {
    const char* name = light.type == LightType::Point ? "point" : "directional";
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Box box = volume.bounds();
    std::vector<glm::dvec3> points(2000);
    std::vector<double> marched(points.size());
    int shadowed = 0;
    for (std::size_t n = 0; n < points.size(); ++n) {
      points[n] = box.min + (box.max - box.min) * glm::dvec3(u(rng), u(rng), u(rng));
      marched[n] = std::exp(-reference::optical_depth_to_light(volume, table, region, light, points[n], step));
      shadowed += marched[n] < 0.5;
    }
    EXPECT_GT(shadowed, 200) << name << ": the check must see shadows, not only open space";
    double previous = 1e9;
    for (int rays : {97, 193, 385}) {
      const TransmittanceGrid grid = TransmittanceGrid::build(volume, table, region, majorants, light, rays, step, 2);
      const TransmittanceGrid one_thread = TransmittanceGrid::build(volume, table, region, majorants, light, rays, step, 1);
      double sum = 0.0, lookups_sum = 0.0;
      for (std::size_t n = 0; n < points.size(); ++n) {
        const double looked_up = grid.at(points[n]);
        ASSERT_TRUE(std::isfinite(looked_up));
        ASSERT_EQ(looked_up, one_thread.at(points[n])) << name << ", " << rays << " rays";
        lookups_sum += std::abs(looked_up - marched[n]);
        sum += std::abs(grid.table_at(points[n]) - marched[n]);
      }
      const double mean = sum / double(points.size()), lookups = lookups_sum / double(points.size());
      std::printf("[measured] %s light, %d^2 rays: mean |table - march| %.3e interpolated, %.3e looked up\n", name,
                  rays, mean, lookups);
      EXPECT_LT(mean, 0.7 * previous) << name << ", " << rays << " rays";
      EXPECT_LT(lookups, 0.3 * mean) << name << ", " << rays << " rays";
      previous = mean;
    }
    EXPECT_LT(previous, 0.02) << name;
  }
}

// The spacing follows the finer of a voxel and a pixel, never below the former 192, and the
// sparse layout stores the medium's steps, not the bundle's.
TEST(LightGrid, RaysFollowTheDataAndStorageTheMedium) {
  const Volume volume = bars_over_floor({256, 256, 24});
  const TransferTable table = sharp_tf().bake(volume.value_min(), volume.value_max());
  const MajorantGrid majorants = MajorantGrid::build(volume, table);
  const Light light = oblique_light();
  const double diagonal = volume.bounds().diagonal();
  const int by_voxels = TransmittanceGrid::rays_for(volume, majorants, light, 0.0, 0.25);
  EXPECT_EQ(by_voxels, int(std::ceil(2.0 * diagonal)) + 1);
  EXPECT_EQ(TransmittanceGrid::rays_for(volume, majorants, light, 0.5, 0.25), int(std::ceil(4.0 * diagonal)) + 1);
  EXPECT_EQ(TransmittanceGrid::rays_for(volume, majorants, light, 0.5, 1e-4), TransmittanceGrid::kMinRays)
      << "the memory budget caps the rays, but never below the former default";
  const Volume small = bars_over_floor({24, 24, 24});
  const MajorantGrid small_majorants = MajorantGrid::build(small, table);
  EXPECT_EQ(TransmittanceGrid::rays_for(small, small_majorants, light, 0.0, 0.25), TransmittanceGrid::kMinRays);
  // A refined reference asks for twice the rays per side, its floor too.
  EXPECT_EQ(TransmittanceGrid::rays_for(volume, majorants, light, 0.0, 0.25, 2.0), int(std::ceil(4.0 * diagonal)) + 1);
  EXPECT_EQ(TransmittanceGrid::rays_for(small, small_majorants, light, 0.0, 0.25, 2.0), 2 * TransmittanceGrid::kMinRays);

  const Volume medium = bars_over_floor({128, 128, 24});
  const MajorantGrid medium_majorants = MajorantGrid::build(medium, table);
  const int rays = TransmittanceGrid::rays_for(medium, medium_majorants, light, 0.0, 0.25);
  const TransmittanceGrid grid = TransmittanceGrid::build(medium, table, MediumRegion{medium.bounds(), {}},
                                                          medium_majorants, light, rays, 0.25, 2);
  const double dense = double(rays) * rays * std::ceil(medium.bounds().diagonal() / 0.25);
  std::printf("[measured] %d^2 rays: %.2f M values stored, %.1f %% of a dense table\n", rays,
              double(grid.stored_values()) / 1e6, 100.0 * double(grid.stored_values()) / dense);
  EXPECT_LT(double(grid.stored_values()), 0.15 * dense);
}

// The image: on voxel-thin bars' shadows the default reference is converged in its light grid:
// refining the rays twice over and halving the light step changes it by under 0.5 % (0.08 %
// measured; 1.6 % with the former fixed 192² grid and plain midpoint steps), a small fraction of
// the errors the GPU's tests judge on such scenes.
TEST(LightGrid, DefaultReferenceIsConvergedOnThinShadows) {
  const BarsView view = bars_view({96, 96, 24}, 96);
  auto render = [&](int rays, double light_step) {
    ReferenceOptions options;
    options.light_rays = rays;
    options.step_world = 0.25;
    options.light_step_world = light_step;
    options.threads = 2;
    int used = 0;
    options.on_light_grid = [&](int r, std::size_t) { used = r; };
    Image image = view.render(options).value();
    return std::pair(std::move(image), used);
  };
  const auto [image, rays] = render(0, 0.0);
  const auto [refined, refined_rays] = render(2 * rays, 0.125);
  const double change = compare_images(image, refined).relative_rmse;
  std::printf("[measured] default %d^2 rays against %d^2 rays at half the light step: %.3e\n", rays, refined_rays,
              change);
  EXPECT_GT(rays, TransmittanceGrid::kMinRays);
  EXPECT_LT(change, 5e-3);
}

// ReferenceOptions::refinement is the same reference with every resolution doubled: exactly the
// image of half the eye and light steps and twice the light rays, given explicitly; out of range
// it is refused.
TEST(LightGrid, RefinementHalvesTheStepsAndDoublesTheRays) {
  const BarsView view = bars_view({24, 24, 12}, 24);
  ReferenceOptions options;
  options.step_world = 0.5;
  options.light_step_world = 0.4;
  options.light_rays = 100;
  options.threads = 2;
  ReferenceOptions refined = options;
  refined.refinement = 1;
  int refined_rays = 0;
  refined.on_light_grid = [&](int r, std::size_t) { refined_rays = r; };
  ReferenceOptions explicit_options = options;
  explicit_options.step_world = 0.25, explicit_options.light_step_world = 0.2, explicit_options.light_rays = 200;
  const Image a = view.render(refined).value();
  const Image b = view.render(explicit_options).value();
  const Image coarse = view.render(options).value();
  EXPECT_EQ(refined_rays, 200);
  EXPECT_EQ(compare_images(a, b).relative_rmse, 0.0);
  EXPECT_GT(compare_images(a, coarse).relative_rmse, 0.0);
  refined.refinement = 5;
  auto refused = view.render(refined);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::InvalidArgument);
}

}  // namespace
}  // namespace vkvol
