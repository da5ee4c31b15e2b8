#include <algorithm>
#include <cmath>
#include <vector>

#include "vkvol/scene.h"

namespace vkvol {

Box visible_bounds(const Volume& volume, const TransferFunction& tf) {
  const glm::ivec3 d = volume.dims();
  if (d.x <= 0 || d.y <= 0 || d.z <= 0) return volume.bounds();
  // Which table entries carry opacity; a value between two entries is visible when either is,
  // as the renderers interpolate between them.
  const TransferTable table = tf.bake(volume.value_min(), volume.value_max());
  const std::size_t n = table.entries.size();
  if (n < 2) return volume.bounds();
  std::vector<char> visible(n, 0);
  for (std::size_t i = 0; i < n; ++i) visible[i] = table.entries[i].w > 0.0f;
  const double scale = double(n - 1);
  glm::ivec3 lo(d), hi(-1);
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j) {
      for (int i = 0; i < d.x; ++i) {
        const double u = table.to_unit(volume.value(i, j, k)) * scale;
        if (!(u == u)) continue;  // NaN voxels show nothing
        const std::size_t e = std::size_t(std::clamp(std::floor(u), 0.0, scale));
        if (!visible[e] && !(e + 1 < n && u > double(e) && visible[e + 1])) continue;
        lo = glm::min(lo, glm::ivec3(i, j, k));
        hi = glm::max(hi, glm::ivec3(i, j, k));
      }
    }
  if (hi.x < 0) return volume.bounds();
  // One voxel more on each side: trilinear samples reach into the neighbouring cell.
  lo = glm::max(lo - 1, glm::ivec3(0));
  hi = glm::min(hi + 1, d - 1);
  return Box{volume.origin() + glm::dvec3(lo) * volume.spacing(), volume.origin() + glm::dvec3(hi) * volume.spacing()};
}

}  // namespace vkvol
