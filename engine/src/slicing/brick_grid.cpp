// The brick grid of sort-last rendering (vkvol/bricks.h): the split, each brick's box and
// stored voxels, and the visibility orders of the grid.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <string>

#include "scene/voxel_rows.h"
#include "slicing/half_angle.h"
#include "vkvol/bricks.h"

namespace vkvol {

std::uint64_t Brick::stored_voxels() const {
  const glm::i64vec3 d = glm::i64vec3(stored_end - stored_first);
  return std::uint64_t(d.x * d.y * d.z);
}

namespace {

// The first cell of brick k of n along an axis of `cells` cells.
int cell_boundary(int k, int n, int cells) { return int(std::int64_t(k) * cells / n); }

}  // namespace

Result<BrickGrid> split_volume(glm::ivec3 dims, glm::ivec3 counts, int ghost) {
  if (glm::any(glm::lessThan(dims, glm::ivec3(1))) || glm::any(glm::lessThan(counts, glm::ivec3(1))) || ghost < 0)
    return make_error(ErrorCode::InvalidArgument, "split_volume: dims and brick counts must be positive, the ghost >= 0");
  BrickGrid grid;
  grid.counts = counts;
  grid.dims = dims;
  for (int a = 0; a < 3; ++a) {
    const int cells = std::max(dims[a] - 1, 1);
    if (counts[a] > cells)
      return make_error(ErrorCode::InvalidArgument, "cannot split " + std::to_string(dims[a]) + " voxels along " +
                                                        std::string(1, "xyz"[a]) + " into " +
                                                        std::to_string(counts[a]) + " bricks");
  }
  for (int z = 0; z < counts.z; ++z)
    for (int y = 0; y < counts.y; ++y)
      for (int x = 0; x < counts.x; ++x) {
        Brick b;
        b.index = {x, y, z};
        for (int a = 0; a < 3; ++a) {
          const int cells = std::max(dims[a] - 1, 1);
          b.first[a] = cell_boundary(b.index[a], counts[a], cells);
          b.end[a] = cell_boundary(b.index[a] + 1, counts[a], cells);
          b.stored_first[a] = std::max(b.first[a] - ghost, 0);
          b.stored_end[a] = std::min(b.end[a] + 1 + ghost, dims[a]);
        }
        grid.bricks.push_back(b);
      }
  return grid;
}

glm::ivec3 brick_counts_for(int n, glm::ivec3 dims) {
  glm::ivec3 counts(1);
  // Prime factors, largest first, each to the axis whose bricks are longest.
  std::vector<int> factors;
  for (int p = 2, m = std::max(n, 1); m > 1;) {
    if (m % p == 0) {
      factors.push_back(p);
      m /= p;
    } else {
      ++p;
    }
  }
  std::sort(factors.rbegin(), factors.rend());
  for (int f : factors) {
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (double(dims[a]) / counts[a] > double(dims[axis]) / counts[axis]) axis = a;
    counts[axis] *= f;
  }
  return counts;
}

int ghost_voxels(const TransferFunction& tf, const RenderSettings& settings, glm::ivec3 dims, glm::dvec3 spacing) {
  int ghost = is_lit(settings.technique) && tf.surface.weight > 0.0 ? 2 : 1;
  if (settings.preintegration != Preintegration::Off) {
    // The slice spacing is at most the box's diagonal over the slices.
    const glm::dvec3 size = glm::dvec3(glm::max(dims - 1, glm::ivec3(1))) * glm::abs(spacing);
    const double step = settings.sample_distance_world > 0.0 ? settings.sample_distance_world
                                                             : glm::length(size) / double(std::max(settings.slices, 1));
    const double voxel = std::min({std::abs(spacing.x), std::abs(spacing.y), std::abs(spacing.z)});
    ghost += int(std::ceil(step / voxel));
  }
  return ghost;
}

VolumeView brick_view(const VolumeView& whole, const Brick& brick) {
  VolumeView v = whole;
  const std::array<std::int64_t, 3> strides = whole.effective_strides();
  std::int64_t offset = 0;
  for (int a = 0; a < 3; ++a) offset += std::int64_t(brick.stored_first[a]) * strides[std::size_t(a)];
  v.data = static_cast<const std::byte*>(whole.data) + offset;
  v.strides = strides;
  v.dims = brick.stored_end - brick.stored_first;
  v.origin = whole.origin + glm::dvec3(brick.stored_first) * whole.spacing;
  return v;
}

WholeVolume describe_whole(const VolumeView& whole) {
  const VoxelRows rows(whole);
  WholeVolume w;
  w.bounds = whole.bounds();
  w.dims = whole.dims;
  w.origin = whole.origin;
  w.spacing = whole.spacing;
  w.value_min = rows.range().min;
  w.value_max = rows.range().max;
  return w;
}

Box owned_box(const Brick& brick, const BrickGrid& grid, glm::dvec3 origin, glm::dvec3 spacing) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Box box;
  for (int a = 0; a < 3; ++a) {
    // Neighbours compute a shared face from the same voxel index, so its bits agree.
    box.min[a] = brick.index[a] == 0 ? -inf : origin[a] + double(brick.first[a]) * spacing[a];
    box.max[a] = brick.index[a] + 1 == grid.counts[a] ? inf : origin[a] + double(brick.end[a]) * spacing[a];
  }
  return box;
}

std::vector<Box> owned_boxes(const BrickGrid& grid, const WholeVolume& whole) {
  std::vector<Box> boxes;
  for (const Brick& b : grid.bricks) boxes.push_back(owned_box(b, grid, whole.origin, whole.spacing));
  return boxes;
}

glm::ivec3 bricks_within(glm::ivec3 dims, int limit, int ghost, glm::ivec3 counts) {
  for (int a = 0; a < 3; ++a) {
    // A brick of c cells stores c + 1 + 2·ghost voxels at most.
    const int cells = std::max(dims[a] - 1, 1), fit = std::max(limit - 1 - 2 * ghost, 1);
    counts[a] = std::max(counts[a], (cells + fit - 1) / fit);
  }
  return counts;
}

namespace {

// The bricks sorted by `key` (ties by index, so every process agrees).
std::vector<int> sorted_by(const BrickGrid& grid, const std::function<int(const Brick&)>& key) {
  std::vector<int> order(grid.bricks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return key(grid.bricks[std::size_t(a)]) < key(grid.bricks[std::size_t(b)]); });
  return order;
}

// Layer of the grid along each axis holding `p` (clamped to the grid): a ray from p crosses the
// layers moving away from it, one at a time, so the sum of layer distances grows along it.
glm::ivec3 layer_of(const BrickGrid& grid, std::span<const Box> owned, glm::dvec3 p) {
  glm::ivec3 layer(0);
  for (const Brick& b : grid.bricks) {
    const Box& box = owned[std::size_t(&b - grid.bricks.data())];
    for (int a = 0; a < 3; ++a)
      if (p[a] >= box.min[a]) layer[a] = std::max(layer[a], b.index[a]);
  }
  return layer;
}

std::vector<int> order_from_point(const BrickGrid& grid, std::span<const Box> owned, glm::dvec3 p) {
  const glm::ivec3 at = layer_of(grid, owned, p);
  return sorted_by(grid, [at](const Brick& b) {
    const glm::ivec3 d = glm::abs(b.index - at);
    return d.x + d.y + d.z;
  });
}

// Along direction `dir` every ray crosses layers in the direction's sign on each axis (none
// where the component is 0: it stays in one layer).
std::vector<int> order_along(const BrickGrid& grid, glm::dvec3 dir) {
  const glm::ivec3 sign(dir.x > 0 ? 1 : dir.x < 0 ? -1 : 0, dir.y > 0 ? 1 : dir.y < 0 ? -1 : 0,
                        dir.z > 0 ? 1 : dir.z < 0 ? -1 : 0);
  return sorted_by(grid, [sign](const Brick& b) { return sign.x * b.index.x + sign.y * b.index.y + sign.z * b.index.z; });
}

}  // namespace

std::vector<int> eye_order(const BrickGrid& grid, std::span<const Box> owned, const Camera& camera) {
  if (camera.projection == Projection::Perspective) return order_from_point(grid, owned, camera.position);
  return order_along(grid, camera.view_dir());
}

std::vector<int> light_order(const BrickGrid& grid, std::span<const Box> owned, const Light& light) {
  if (light.type == LightType::Point) return order_from_point(grid, owned, light.position);
  return order_along(grid, light.direction);
}

}  // namespace vkvol
