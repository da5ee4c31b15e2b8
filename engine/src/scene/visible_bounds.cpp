#include <algorithm>
#include <cmath>
#include <vector>

#include "scene/voxel_rows.h"
#include "vkvol/scene.h"

namespace vkvol {

Box visible_bounds(const Volume& volume, const TransferFunction& tf) { return visible_bounds(VolumeView(volume), tf); }

Box visible_bounds(const VolumeView& view, const TransferFunction& tf) {
  if (!view.validate().ok()) return view.bounds();
  const VoxelRows rows(view);
  return visible_part(view, tf, rows.range().min, rows.range().max).value_or(view.bounds());
}

std::optional<Box> visible_part(const VolumeView& view, const TransferFunction& tf, double value_min,
                                double value_max) {
  if (!view.validate().ok()) return view.bounds();
  const glm::ivec3 d = view.dims;
  // The values as the renderer sees them (non-finite ones as the extremes), in its table.
  const VoxelRows rows(view);
  const TransferTable table = tf.bake(value_min, value_max);
  const std::size_t n = table.entries.size();
  if (n < 2) return view.bounds();
  // Which table entries carry opacity; a value between two entries is visible when either is,
  // as the renderers interpolate between them.
  std::vector<char> visible(n, 0);
  for (std::size_t i = 0; i < n; ++i) visible[i] = table.entries[i].w > 0.0f;
  const double scale = double(n - 1);
  std::vector<double> row(std::size_t(d.x));
  glm::ivec3 lo(d), hi(-1);
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j) {
      rows.read(j, k, row.data());
      for (int i = 0; i < d.x; ++i) {
        const double u = table.to_unit(row[std::size_t(i)]) * scale;
        if (!(u == u)) continue;
        const std::size_t e = std::size_t(std::clamp(std::floor(u), 0.0, scale));
        if (!visible[e] && !(e + 1 < n && u > double(e) && visible[e + 1])) continue;
        lo = glm::min(lo, glm::ivec3(i, j, k));
        hi = glm::max(hi, glm::ivec3(i, j, k));
      }
    }
  if (hi.x < 0) return std::nullopt;
  // One voxel more on each side: trilinear samples reach into the neighbouring cell.
  lo = glm::max(lo - 1, glm::ivec3(0));
  hi = glm::min(hi + 1, d - 1);
  return Box{view.origin + glm::dvec3(lo) * view.spacing, view.origin + glm::dvec3(hi) * view.spacing};
}

}  // namespace vkvol
