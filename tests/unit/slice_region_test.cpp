// Brick-level empty-space skipping: a plane's polygon must contain its cut through every visible
// brick (or the image would change) and should be much smaller than the box where data is sparse.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slicing/data_bounds.h"
#include "slicing/plane_box.h"
#include "slicing/slice_region.h"

namespace vkvol::slicing {
namespace {

// σ > 0 above half the range, transparent below.
TransferTable step_table() {
  TransferTable t;
  t.domain_min = 0.0, t.domain_max = 1.0;
  t.entries.assign(256, glm::vec4(1.0f, 1.0f, 1.0f, 0.0f));
  for (int i = 128; i < 256; ++i) t.entries[i].a = 1.0f;
  return t;
}

// Random voxels set to 1 in a volume of zeros, so visible bricks are scattered with holes.
Volume scattered(int n, int voxels, unsigned seed) {
  Volume v = Volume::create(glm::ivec3(n), VoxelType::Float32).value();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> at(0, n - 1);
  for (int i = 0; i < voxels; ++i) v.set_value(at(rng), at(rng), at(rng), 1.0);
  v.update_range();
  return v;
}

// Is `p` inside the convex polygon (CCW about `normal`), with a tolerance in world units?
bool inside(const std::vector<glm::dvec3>& poly, glm::dvec3 normal, glm::dvec3 p, double tol) {
  const glm::dvec3 n = glm::normalize(normal);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const glm::dvec3 a = poly[i], b = poly[(i + 1) % poly.size()];
    const glm::dvec3 inward = glm::normalize(glm::cross(n, b - a));
    if (glm::dot(p - a, inward) < -tol) return false;
  }
  return true;
}

TEST(SliceRegion, HullContainsEveryVisibleBrickCut) {
  const Volume v = scattered(80, 12, 7);
  const DataBounds bounds = tight_data_bounds(compute_brick_ranges(VoxelRows(v)), step_table());
  ASSERT_TRUE(bounds.has_data);
  // Every visible brick, interior ones included, as the reference set.
  std::vector<Box> visible;
  const BrickRanges ranges = compute_brick_ranges(VoxelRows(v));
  for (int bz = 0; bz < ranges.dims.z; ++bz)
    for (int by = 0; by < ranges.dims.y; ++by)
      for (int bx = 0; bx < ranges.dims.x; ++bx) {
        const std::size_t b = (std::size_t(bz) * ranges.dims.y + by) * ranges.dims.x + bx;
        if (ranges.max[b] < 0.49f) continue;
        const glm::dvec3 lo = glm::dvec3(glm::ivec3(bx, by, bz) * BrickRanges::kBrick);
        visible.push_back({glm::max(lo - 0.5, glm::dvec3(0.0)), glm::min(lo + 16.5, glm::dvec3(79.0))});
      }
  ASSERT_EQ(visible.size(), bounds.visible_bricks);

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const SliceRegion region(bounds.box, bounds.hull_bricks, bounds.brick_size_world);
  int planes_with_data = 0;
  double hull_area = 0.0, box_area = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    glm::dvec3 n{u(rng), u(rng), u(rng)};
    if (glm::length(n) < 0.1) continue;
    n = glm::normalize(n);
    const double offset = glm::dot(n, glm::dvec3(39.5)) + 40.0 * u(rng);
    const std::vector<glm::dvec3> hull = PlaneSweep(region, n).polygon(offset);
    const std::vector<glm::dvec3> box_poly = intersect_plane_box(bounds.box, n, offset);
    for (const Box& b : visible) {
      const std::vector<glm::dvec3> cut = intersect_plane_box(b, n, offset);
      if (cut.size() < 3) continue;
      ++planes_with_data;
      for (const glm::dvec3& p : cut) ASSERT_TRUE(inside(hull, n, p, 1e-9)) << "trial " << trial;
    }
    for (const glm::dvec3& p : hull) ASSERT_TRUE(inside(box_poly, n, p, 1e-9)) << "hull leaves the tight box";
    hull_area += polygon_area(hull);
    box_area += polygon_area(box_poly);
  }
  EXPECT_GT(planes_with_data, 100);
  EXPECT_LT(hull_area, 0.8 * box_area) << "sparse data: the hulls are smaller than the box";
  std::printf("[measured] hull area / tight box area over 300 planes: %.3f\n", hull_area / box_area);
}

TEST(SliceRegion, InteriorBricksAreNotNeededForTheHull) {
  // A solid block of visible bricks: only its shell is kept.
  Volume v = Volume::create(glm::ivec3(81), VoxelType::Float32).value();
  for (int k = 0; k < 81; ++k)
    for (int j = 0; j < 81; ++j)
      for (int i = 0; i < 81; ++i) v.set_value(i, j, k, 1.0);
  v.update_range();
  const DataBounds bounds = tight_data_bounds(compute_brick_ranges(VoxelRows(v)), step_table());
  EXPECT_EQ(bounds.visible_bricks, 125u);
  EXPECT_EQ(bounds.hull_bricks.size(), 125u - 27u);
  // The hull of the shell's cut is the box's cut.
  const SliceRegion region(bounds.box, bounds.hull_bricks, bounds.brick_size_world);
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
  const double offset = glm::dot(n, glm::dvec3(40.0));
  EXPECT_NEAR(polygon_area(PlaneSweep(region, n).polygon(offset)),
              polygon_area(intersect_plane_box(bounds.box, n, offset)), 1e-9 * 80.0 * 80.0);
}

TEST(SliceRegion, LargeMarginFallsBackToTheGrownBox) {
  const Volume v = scattered(64, 3, 11);
  const DataBounds bounds = tight_data_bounds(compute_brick_ranges(VoxelRows(v)), step_table());
  const SliceRegion region = SliceRegion(bounds.box, bounds.hull_bricks, bounds.brick_size_world).grown(20.0);
  const glm::dvec3 n(0.0, 0.0, 1.0);
  const double z = bounds.box.center().z;
  const Box grown{bounds.box.min - glm::dvec3(20.0), bounds.box.max + glm::dvec3(20.0)};
  EXPECT_NEAR(polygon_area(PlaneSweep(region, n).polygon(z)), polygon_area(intersect_plane_box(grown, n, z)), 1e-6);
}

TEST(SliceRegion, PlanesThroughBrickFacesAndCornersAreFinite) {
  const Volume v = scattered(49, 20, 5);
  const DataBounds bounds = tight_data_bounds(compute_brick_ranges(VoxelRows(v)), step_table());
  const SliceRegion region(bounds.box, bounds.hull_bricks, bounds.brick_size_world);
  // Axis planes exactly on brick faces and diagonal planes through brick corners.
  for (double o : {15.5, 16.0, 16.5, 32.0, 32.5, 48.0}) {
    for (glm::dvec3 n : {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::normalize(glm::dvec3(1, 1, 1)),
                         glm::normalize(glm::dvec3(1, -1, 0))}) {
      const double offset = n == glm::dvec3(1, 0, 0) || n == glm::dvec3(0, 1, 0) ? o : o * (n.x + n.y + n.z);
      for (const glm::dvec3& p : PlaneSweep(region, n).polygon(offset)) {
        ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
        EXPECT_NEAR(glm::dot(n, p), offset, 1e-9 * 49.0);
      }
    }
  }
}

}  // namespace
}  // namespace vkvol::slicing
