#include "io/loader_common.h"

#include <algorithm>
#include <cstdint>
#include <sstream>

namespace vkvol::io {

std::string dims_string(glm::ivec3 d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

Result<PlacedGeometry> place_axis_aligned(const SourceGeometry& s, const std::string& name) {
  double scale = 0.0;
  for (double e : s.direction) {
    if (!std::isfinite(e)) return make_error(ErrorCode::Parse, name + ": direction matrix is not finite");
    scale = std::max(scale, std::fabs(e));
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (r != c && std::fabs(s.direction[r * 3 + c]) > 1e-6 * scale)
        return make_error(ErrorCode::Unsupported,
                          name + ": rotated volumes are not supported (the direction matrix is not "
                                 "diagonal); resample it to an axis-aligned grid");
  PlacedGeometry p;
  static const char* kAxis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const double step = s.spacing[a] * s.direction[a * 3 + a];
    if (!std::isfinite(step) || step == 0.0)
      return make_error(ErrorCode::Parse, name + ": spacing along " + kAxis[a] +
                                              " must be finite and non-zero");
    if (!std::isfinite(s.origin[a]))
      return make_error(ErrorCode::Parse, name + ": origin is not finite");
    p.flip[a] = step < 0.0;
    p.spacing[a] = std::fabs(step);
    // Flipping moves the first sample to the far end, so the box keeps its place.
    p.origin[a] = p.flip[a] ? s.origin[a] + double(s.dims[a] - 1) * step : s.origin[a];
  }
  return p;
}

void flip_axis(Volume& v, int axis) {
  const glm::ivec3 d = v.dims();
  const std::size_t size = voxel_size_bytes(v.type());
  std::byte* base = v.data();
  auto at = [&](glm::ivec3 c) {
    return base + ((std::size_t(c.z) * std::size_t(d.y) + std::size_t(c.y)) * std::size_t(d.x) +
                   std::size_t(c.x)) * size;
  };
  glm::ivec3 lim = d;
  lim[axis] = d[axis] / 2;
  for (int k = 0; k < lim.z; ++k)
    for (int j = 0; j < lim.y; ++j)
      for (int i = 0; i < lim.x; ++i) {
        glm::ivec3 c{i, j, k}, m = c;
        m[axis] = d[axis] - 1 - c[axis];
        std::swap_ranges(at(c), at(c) + size, at(m));
      }
  v.update_range();
}

std::vector<std::string> apply_flips(Volume& v, const PlacedGeometry& p) {
  std::string axes;
  static const char* kAxis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    if (p.flip[a]) {
      flip_axis(v, a);
      axes += (axes.empty() ? "" : ",") + std::string(kAxis[a]);
    }
  if (axes.empty()) return {};
  return {"flipped " + axes};
}

std::size_t replace_non_finite(Volume& v) {
  if (v.type() != VoxelType::Float32) return 0;
  float* p = reinterpret_cast<float*>(v.data());
  const std::size_t n = v.voxel_count();
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(p[i])) {
      lo = std::min(lo, p[i]);
      hi = std::max(hi, p[i]);
    } else {
      ++bad;
    }
  }
  if (bad == 0) return 0;
  // The rule: NaN and -Inf become the finite minimum, +Inf the finite maximum, so a transfer
  // function sees only the data's own range; a volume with no finite voxel becomes all 0.
  if (lo > hi) lo = hi = 0.0f;
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(p[i])) p[i] = (p[i] == std::numeric_limits<float>::infinity()) ? hi : lo;
  v.update_range();
  return bad;
}

Result<int> choose_component(int components, int requested, const std::string& name) {
  if (components > 1 && requested < 0)
    return make_error(ErrorCode::InvalidArgument, name + " has " + std::to_string(components) +
                                                      " components; choose one with --component");
  if (requested >= components || requested < -1)
    return make_error(ErrorCode::InvalidArgument, name + ": component " + std::to_string(requested) +
                                                      " is out of range; the file has " + std::to_string(components) +
                                                      " component(s)");
  return requested < 0 ? 0 : requested;
}

void finish_volume(Volume& volume, const PlacedGeometry& placed, const std::string& label,
                   std::vector<std::string> notes) {
  for (auto& n : apply_flips(volume, placed)) notes.push_back(n);
  if (const std::size_t bad = replace_non_finite(volume))
    notes.push_back("replaced " + std::to_string(bad) + " non-finite voxels");
  volume.description = make_description(label, notes);
}

std::string make_description(const std::string& base, const std::vector<std::string>& notes) {
  std::string s = base;
  for (const auto& n : notes) s += ", " + n;
  return s;
}

}  // namespace vkvol::io
