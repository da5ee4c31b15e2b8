#include "slicing/data_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vkvol::slicing {

BrickRanges compute_brick_ranges(const VoxelRows& volume) {
  BrickRanges r;
  const glm::ivec3 d = volume.dims();
  if (d.x <= 0 || d.y <= 0 || d.z <= 0) return r;
  constexpr int B = BrickRanges::kBrick;
  r.voxels = d;
  r.bounds = volume.view().bounds();
  std::vector<double> row(std::size_t(d.x));
  // Cells span voxel i..i+1; an axis with one voxel has one degenerate brick.
  auto bricks = [](int n) { return std::max(1, (n - 1 + B - 1) / B); };
  r.dims = {bricks(d.x), bricks(d.y), bricks(d.z)};
  const std::size_t count = std::size_t(r.dims.x) * r.dims.y * r.dims.z;
  r.min.assign(count, std::numeric_limits<float>::infinity());
  r.max.assign(count, -std::numeric_limits<float>::infinity());
  // Each voxel widens every brick whose corner set contains it (up to 2 per axis).
  for (int k = 0; k < d.z; ++k) {
    const int bz0 = std::min(k / B, r.dims.z - 1), bz1 = (k % B == 0 && k > 0) ? k / B - 1 : bz0;
    for (int j = 0; j < d.y; ++j) {
      volume.read(j, k, row.data());
      const int by0 = std::min(j / B, r.dims.y - 1), by1 = (j % B == 0 && j > 0) ? j / B - 1 : by0;
      for (int i = 0; i < d.x; ++i) {
        const int bx0 = std::min(i / B, r.dims.x - 1), bx1 = (i % B == 0 && i > 0) ? i / B - 1 : bx0;
        const float v = float(row[std::size_t(i)]);
        for (int bz = std::min(bz0, bz1); bz <= std::max(bz0, bz1); ++bz)
          for (int by = std::min(by0, by1); by <= std::max(by0, by1); ++by)
            for (int bx = std::min(bx0, bx1); bx <= std::max(bx0, bx1); ++bx) {
              const std::size_t b = (std::size_t(bz) * r.dims.y + by) * r.dims.x + bx;
              r.min[b] = std::min(r.min[b], v);
              r.max[b] = std::max(r.max[b], v);
            }
      }
    }
  }
  return r;
}

DataBounds tight_data_bounds(const BrickRanges& ranges, const TransferTable& table) {
  DataBounds out;
  out.box = ranges.bounds;
  out.total_bricks = std::uint64_t(ranges.min.size());
  const int n = int(table.entries.size());
  if (ranges.empty() || n == 0) return out;
  // visible_upto[i]: entries 0..i−1 with σ > 0, so any index range is answered in O(1).
  std::vector<int> visible_upto(std::size_t(n) + 1, 0);
  for (int i = 0; i < n; ++i) visible_upto[i + 1] = visible_upto[i] + (table.entries[i].a > 0.0f ? 1 : 0);
  const double scale = double(n - 1);
  auto reaches_visible = [&](double lo, double hi) {
    const double u_lo = table.to_unit(lo), u_hi = table.to_unit(hi);
    // A coordinate the table cannot place (a domain wider than double can divide): keep the brick.
    if (std::isnan(u_lo) || std::isnan(u_hi)) return true;
    // One extra entry each side: the GPU maps values to table coordinates in float.
    const double a = std::floor(std::clamp(u_lo, 0.0, 1.0) * scale) - 1.0;
    const double b = std::ceil(std::clamp(u_hi, 0.0, 1.0) * scale) + 1.0;
    const int i0 = int(std::clamp(a, 0.0, scale)), i1 = int(std::clamp(b, 0.0, scale));
    return visible_upto[i1 + 1] - visible_upto[i0] > 0;
  };

  constexpr int B = BrickRanges::kBrick;
  const glm::ivec3 dims = ranges.dims;
  auto index = [&](int bx, int by, int bz) { return (std::size_t(bz) * dims.y + by) * dims.x + bx; };
  std::vector<bool> visible(ranges.min.size(), false);
  glm::ivec3 lo(std::numeric_limits<int>::max()), hi(std::numeric_limits<int>::min());
  for (int bz = 0; bz < dims.z; ++bz)
    for (int by = 0; by < dims.y; ++by)
      for (int bx = 0; bx < dims.x; ++bx) {
        const std::size_t b = index(bx, by, bz);
        if (!reaches_visible(ranges.min[b], ranges.max[b])) continue;
        visible[b] = true;
        ++out.visible_bricks;
        lo = glm::min(lo, glm::ivec3(bx, by, bz));
        hi = glm::max(hi, glm::ivec3(bx, by, bz));
      }
  if (out.visible_bricks == 0) {
    out.box = Box{ranges.bounds.center(), ranges.bounds.center()};
    return out;
  }
  out.has_data = true;
  // Brick b covers voxel coordinates [b·B, (b+1)·B]; half a voxel more each side covers the
  // GPU's coordinate rounding. Axes of one voxel keep the original (degenerate) extent.
  const glm::dvec3 last = glm::dvec3(glm::max(ranges.voxels - 1, glm::ivec3(1)));
  const glm::dvec3 world_per_voxel = ranges.bounds.size() / last;
  auto world_box = [&](glm::ivec3 first, glm::ivec3 end) {
    const glm::dvec3 v0 = glm::clamp(glm::dvec3(first * B) - 0.5, glm::dvec3(0.0), last);
    const glm::dvec3 v1 = glm::clamp(glm::dvec3(end * B) + 0.5, glm::dvec3(0.0), last);
    Box w{ranges.bounds.min + v0 * world_per_voxel, ranges.bounds.min + v1 * world_per_voxel};
    for (int a = 0; a < 3; ++a)
      if (ranges.voxels[a] <= 1) {
        w.min[a] = ranges.bounds.min[a];
        w.max[a] = ranges.bounds.max[a];
      }
    return w;
  };
  out.box = world_box(lo, hi + 1);
  const glm::dvec3 brick_world = double(B) * world_per_voxel;
  out.brick_size_world = std::min({brick_world.x, brick_world.y, brick_world.z});

  auto visible_at = [&](int bx, int by, int bz) {
    if (bx < 0 || by < 0 || bz < 0 || bx >= dims.x || by >= dims.y || bz >= dims.z) return false;
    return bool(visible[index(bx, by, bz)]);
  };
  for (int bz = 0; bz < dims.z; ++bz)
    for (int by = 0; by < dims.y; ++by)
      for (int bx = 0; bx < dims.x; ++bx) {
        if (!visible[index(bx, by, bz)]) continue;
        bool interior = true;
        for (int dz = -1; dz <= 1 && interior; ++dz)
          for (int dy = -1; dy <= 1 && interior; ++dy)
            for (int dx = -1; dx <= 1 && interior; ++dx) interior = visible_at(bx + dx, by + dy, bz + dz);
        if (!interior) out.hull_bricks.push_back(world_box({bx, by, bz}, glm::ivec3(bx, by, bz) + 1));
      }
  return out;
}

}  // namespace vkvol::slicing
