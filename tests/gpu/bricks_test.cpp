// Sort-last rendering on one device (vkvol/bricks.h): bricks rendered in turn and composited
// equal the whole volume's render.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/bricks.h"

namespace vkvol {
namespace {

using test::GpuTest;

TEST(BrickGrid, SplitsCellsAndKeepsGhosts) {
  auto grid = split_volume({33, 17, 9}, {2, 1, 3}, 1);
  ASSERT_TRUE(grid.ok()) << grid.error().message;
  ASSERT_EQ(grid->bricks.size(), 6u);
  const Brick& b = grid->bricks[1];  // x = 1, y = 0, z = 0
  EXPECT_EQ(b.index, glm::ivec3(1, 0, 0));
  EXPECT_EQ(b.first.x, 16);
  EXPECT_EQ(b.end.x, 32);
  EXPECT_EQ(b.stored_first.x, 15);  // one ghost voxel
  EXPECT_EQ(b.stored_end.x, 33);    // the far voxel, clamped
  // Every cell belongs to exactly one brick on each axis.
  int cells_z = 0;
  for (const Brick& k : grid->bricks)
    if (k.index.x == 0 && k.index.y == 0) cells_z += k.end.z - k.first.z;
  EXPECT_EQ(cells_z, 8);
  EXPECT_FALSE(split_volume({3, 3, 3}, {3, 1, 1}, 1).ok());  // two cells, three bricks
  EXPECT_EQ(brick_counts_for(8, {64, 64, 64}), glm::ivec3(2, 2, 2));
  // Ghosts: one voxel, two with surfaces, and a pre-integrated slab's reach (a slice spacing).
  RenderSettings s;
  s.technique = Technique::HalfAngle;
  s.preintegration = Preintegration::Off;
  TransferFunction tf;
  EXPECT_EQ(ghost_voxels(tf, s, {65, 65, 65}, glm::dvec3(1.0)), 1);
  tf.surface.weight = 0.5;
  EXPECT_EQ(ghost_voxels(tf, s, {65, 65, 65}, glm::dvec3(1.0)), 2);
  s.preintegration = Preintegration::Auto;
  s.slices = 16;  // the diagonal, 110.9 voxels, over 16 slices: 7 voxels
  EXPECT_EQ(ghost_voxels(tf, s, {65, 65, 65}, glm::dvec3(1.0)), 9);
  EXPECT_EQ(brick_counts_for(2, {16, 64, 32}), glm::ivec3(1, 2, 1));
}

TEST(BrickGrid, OwnedBoxesShareFacesAndOpenOnTheVolumesFaces) {
  auto grid = split_volume({9, 9, 9}, {2, 1, 1}, 1);
  ASSERT_TRUE(grid.ok());
  const Box a = owned_box(grid->bricks[0], *grid, glm::dvec3(0.0), glm::dvec3(0.25));
  const Box b = owned_box(grid->bricks[1], *grid, glm::dvec3(0.0), glm::dvec3(0.25));
  EXPECT_EQ(a.max.x, b.min.x);
  EXPECT_EQ(a.max.x, 1.0);
  EXPECT_TRUE(std::isinf(a.min.x) && std::isinf(b.max.x) && std::isinf(a.min.y) && std::isinf(a.max.z));
}

TEST(BrickGrid, OrdersFollowTheRays) {
  auto grid = split_volume({9, 9, 9}, {2, 2, 1}, 1);
  ASSERT_TRUE(grid.ok());
  std::vector<Box> owned;
  for (const Brick& b : grid->bricks) owned.push_back(owned_box(b, *grid, glm::dvec3(0.0), glm::dvec3(1.0)));
  Light light;
  light.direction = {-1.0, 0.5, 0.0};  // towards −x, +y: brick (1, 0) first, (0, 1) last
  const std::vector<int> order = light_order(*grid, owned, light);
  EXPECT_EQ(order.front(), 1);
  EXPECT_EQ(order.back(), 2);
  Light point;
  point.type = LightType::Point;
  point.position = {2.0, 6.0, 4.0};  // in brick (0, 1)
  EXPECT_EQ(light_order(*grid, owned, point).front(), 2);
  EXPECT_EQ(light_order(*grid, owned, point).back(), 1);
}

class Bricked : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    volume_ = test::smooth_blobs(32);
    settings_.width = settings_.height = 64;
    settings_.slices = 96;
    settings_.precision = Precision::Float32;
    settings_.background = {0.1, 0.2, 0.3, 1.0};
    tf_ = test::ramp_tf(0.6, 0.05);
  }
  // Lights that cross the brick faces, run along them, pass the 90° half-angle flip (for an eye
  // along `view`), and a point light.
  std::vector<Light> lights_for(glm::dvec3 view, bool oblique = true) const {
    std::vector<Light> lights;
    std::vector<glm::dvec3> directions = {{0.2, -1.0, 0.1}, {1.0, 0.0, 0.0}, -view + glm::dvec3(0.05, 0.0, 0.0)};
    if (oblique) directions.push_back({-0.6, 0.3, 0.9});
    for (glm::dvec3 dir : directions) {
      Light light;
      light.direction = dir;
      light.intensity = 12.0;
      lights.push_back(light);
    }
    Light point;
    point.type = LightType::Point;
    point.position = volume_.bounds().center() + glm::dvec3(1.5, 2.0, 0.5);
    point.intensity = 40.0;
    lights.push_back(point);
    return lights;
  }
  // The bricked render's relative RMSE against the whole volume's, both from the same engine.
  double error(glm::ivec3 counts, const Camera& camera, const Light* light) {
    std::span<const Light> lights = light ? std::span<const Light>(light, 1) : std::span<const Light>();
    EXPECT_TRUE(engine().set_volume(volume_).ok());
    auto whole = engine().render(tf_, camera, lights, settings_);
    EXPECT_TRUE(whole.ok()) << whole.error().message;
    auto bricked = render_bricked(engine(), volume_, counts, tf_, camera, lights, settings_);
    EXPECT_TRUE(bricked.ok()) << bricked.error().message;
    if (!whole.ok() || !bricked.ok()) return INFINITY;
    EXPECT_TRUE(bricked->all_finite());
    return compare_images(*bricked, *whole).relative_rmse;
  }
  Volume volume_;
  RenderSettings settings_;
  TransferFunction tf_;
};

TEST_F(Bricked, ViewAlignedEqualsTheWholeRender) {
  settings_.technique = Technique::ViewAligned;
  for (glm::dvec3 view : {glm::dvec3(0.3, -0.4, -1.0), glm::dvec3(1.0, 0.0, 0.0), glm::dvec3(-0.7, 0.7, 0.2)})
    for (auto projection : {Projection::Orthographic, Projection::Perspective}) {
      const Camera camera = Camera::fit(volume_.bounds(), view, projection, 1.0);
      for (glm::ivec3 counts : {glm::ivec3(2, 1, 1), glm::ivec3(1, 2, 2), glm::ivec3(2, 2, 2)})
        EXPECT_LT(error(counts, camera, nullptr), 1e-5) << counts.x << counts.y << counts.z;
    }
}

// Half-angle shadows across bricks: the light scan in the light's order and the eye passes lit
// from the bricks' summed light histories read, at inner faces too, the light of the whole render.
// Lights from several directions: along the brick faces, past the 90° half-angle flip (the eye
// passes then run back to front), a point light; orthographic and perspective eyes.
TEST_F(Bricked, HalfAngleEqualsTheWholeRender) {
  settings_.technique = Technique::HalfAngle;
  const glm::dvec3 view(0.3, -0.4, -1.0);
  const std::vector<Light> lights = lights_for(view);
  for (auto projection : {Projection::Orthographic, Projection::Perspective}) {
    const Camera camera = Camera::fit(volume_.bounds(), view, projection, 1.0);
    for (const Light& light : lights)
      for (glm::ivec3 counts : {glm::ivec3(2, 1, 1), glm::ivec3(1, 2, 2), glm::ivec3(2, 2, 2)})
        EXPECT_LT(error(counts, camera, &light), 1e-5)
            << (light.type == LightType::Point ? "point" : "directional") << " (" << light.direction.x << " "
            << light.direction.y << " " << light.direction.z << ") bricks " << counts.x << counts.y << counts.z;
  }
}

// Pre-integrated slabs reach beyond their sample; the ghost layer holds the reach.
TEST_F(Bricked, PreintegratedEqualsTheWholeRender) {
  settings_.preintegration = Preintegration::On;
  const Camera camera = Camera::fit(volume_.bounds(), {0.3, -0.4, -1.0}, Projection::Perspective, 1.0);
  Light light;
  light.direction = {0.2, -1.0, 0.1};
  light.intensity = 12.0;
  for (Technique t : {Technique::ViewAligned, Technique::HalfAngle}) {
    settings_.technique = t;
    EXPECT_LT(error({2, 2, 1}, camera, t == Technique::HalfAngle ? &light : nullptr), 1e-5) << to_string(t);
  }
}

// Translucency's blur crosses the inner faces: every brick's light passes run whole, from all
// bricks' light samples. Kniss's hand-set model and the physical one; a directional light across
// and along the faces and past the 90° flip, and a point light.
TEST_F(Bricked, TranslucentEqualsTheWholeRender) {
  settings_.technique = Technique::Translucent;
  settings_.slices = 64;
  tf_.points.back().transport = glm::dvec3(0.9, 0.7, 0.5);
  tf_.indirect.blur_angle_deg = 25.0;
  tf_.indirect.blur_reference_distance = 4.0;
  const glm::dvec3 view(0.3, -0.4, -1.0);
  const std::vector<Light> lights = lights_for(view, false);
  const Camera camera = Camera::fit(volume_.bounds(), view, Projection::Perspective, 1.0);
  for (IndirectModel model : {IndirectModel::Kniss, IndirectModel::Physical}) {
    tf_.indirect.model = model;
    for (const Light& light : lights)
      for (glm::ivec3 counts : {glm::ivec3(2, 1, 1), glm::ivec3(2, 2, 2)})
        EXPECT_LT(error(counts, camera, &light), 1e-5)
            << (model == IndirectModel::Physical ? "physical" : "kniss")
            << (light.type == LightType::Point ? " point" : " directional") << " (" << light.direction.x << " "
            << light.direction.y << " " << light.direction.z << ") bricks " << counts.x << counts.y << counts.z;
  }
}

// A brick's translucent frame without the bricks' light samples has no light to draw: refused.
TEST_F(Bricked, TranslucentFrameNeedsTheLightSamples) {
  settings_.technique = Technique::Translucent;
  tf_.indirect.blur_angle_deg = 25.0;
  Light light;
  const Camera camera = Camera::fit(volume_.bounds(), {0, 0, -1}, Projection::Orthographic, 1.0);
  auto grid = split_volume(volume_.dims(), {2, 1, 1}, 1);
  ASSERT_TRUE(grid.ok());
  const WholeVolume whole = describe_whole(volume_);
  ASSERT_TRUE(engine().set_volume(brick_view(volume_, grid->bricks[0])).ok());
  engine().clear_light_samples();
  auto image = engine().render_brick(tf_, camera, {&light, 1}, settings_, {whole, owned_boxes(*grid, whole)[0], {}});
  ASSERT_FALSE(image.ok());
  EXPECT_NE(image.error().message.find("no light samples"), std::string::npos) << image.error().message;
}

// The history's light is the light buffer's own: 32f, and not for view-aligned slicing.
TEST_F(Bricked, HalfAngleNeedsThirtyTwoBitLight) {
  settings_.technique = Technique::HalfAngle;
  settings_.precision = Precision::Float16;
  Light light;
  const Camera camera = Camera::fit(volume_.bounds(), {0, 0, -1}, Projection::Orthographic, 1.0);
  auto image = render_bricked(engine(), volume_, {2, 1, 1}, tf_, camera, {&light, 1}, settings_);
  ASSERT_FALSE(image.ok());
  EXPECT_NE(image.error().message.find("32f"), std::string::npos) << image.error().message;
}

}  // namespace
}  // namespace vkvol
