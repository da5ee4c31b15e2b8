#include "io/loader_common.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <sstream>

#include "util/text.h"

namespace vkvol::io {

std::string dims_string(glm::ivec3 d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

namespace {

// Source axes onto world axes, with mirroring, in one copy (the flips alone are done in place).
Result<Volume> reorder_axes(const Volume& source, const PlacedGeometry& p) {
  VKVOL_ASSIGN(Volume out, Volume::create(p.dims, source.type(), p.spacing, p.origin));
  const glm::ivec3 sd = source.dims();
  const std::size_t size = voxel_size_bytes(source.type());
  const std::size_t source_stride[3] = {1, std::size_t(sd.x), std::size_t(sd.x) * std::size_t(sd.y)};
  std::size_t stride[3], start = 0;  // source offsets per step along each world axis
  std::ptrdiff_t step[3];
  for (int w = 0; w < 3; ++w) {
    stride[w] = source_stride[p.source_axis[std::size_t(w)]];
    step[w] = p.flip[std::size_t(w)] ? -std::ptrdiff_t(stride[w]) : std::ptrdiff_t(stride[w]);
    if (p.flip[std::size_t(w)]) start += std::size_t(p.dims[w] - 1) * stride[w];
  }
  const std::byte* in = source.data();
  std::byte* o = out.data();
  for (int k = 0; k < p.dims.z; ++k)
    for (int j = 0; j < p.dims.y; ++j) {
      std::ptrdiff_t at = std::ptrdiff_t(start) + k * step[2] + j * step[1];
      for (int i = 0; i < p.dims.x; ++i, at += step[0], o += size) std::memcpy(o, in + std::size_t(at) * size, size);
    }
  out.update_range();
  return out;
}

}  // namespace

Result<PlacedGeometry> place_axis_aligned(const SourceGeometry& s, const std::string& name) {
  static const char* kAxis[3] = {"x", "y", "z"};
  for (double e : s.direction)
    if (!std::isfinite(e)) return make_error(ErrorCode::Parse, name + ": direction matrix is not finite");
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(s.origin[a])) return make_error(ErrorCode::Parse, name + ": origin is not finite");
  PlacedGeometry p;
  p.anatomy = s.anatomy;
  // Each source axis goes to the world axis its direction is nearest; the angle between the two
  // is how far this grid is from the axis-aligned one it is shown on.
  std::array<bool, 3> taken{false, false, false};
  for (int c = 0; c < 3; ++c) {
    const glm::dvec3 column(s.direction[c], s.direction[3 + c], s.direction[6 + c]);
    const double length = glm::length(column);
    const double step_length = std::fabs(s.spacing[c]) * length;
    if (!std::isfinite(step_length) || step_length == 0.0)
      return make_error(ErrorCode::Parse, name + ": spacing along " + kAxis[c] + " must be finite and non-zero");
    int w = 0;
    for (int r = 1; r < 3; ++r)
      if (std::fabs(column[r]) > std::fabs(column[w])) w = r;
    const double cosine = std::fabs(column[w]) / length;
    const double degrees = glm::degrees(std::acos(std::clamp(cosine, 0.0, 1.0)));
    if (taken[std::size_t(w)] || degrees > kMaxRotationDeg)
      return make_error(ErrorCode::Unsupported,
                        name + ": the grid is rotated " + std::to_string(int(std::lround(degrees))) +
                            " degrees from the world axes (vkvol shows grids within " +
                            std::to_string(int(kMaxRotationDeg)) + " degrees on the nearest axis-aligned "
                            "one); resample it to an axis-aligned grid");
    taken[std::size_t(w)] = true;
    p.rotation_deg = std::max(p.rotation_deg, degrees);
    const double step = std::copysign(step_length, s.spacing[c] * column[w]);
    p.source_axis[std::size_t(w)] = c;
    p.dims[w] = s.dims[c];
    p.flip[std::size_t(w)] = step < 0.0;
    p.spacing[w] = std::fabs(step);
    // Mirroring moves the first sample to the far end, so the box keeps its place.
    p.origin[w] = p.flip[std::size_t(w)] ? s.origin[w] + double(s.dims[c] - 1) * step : s.origin[w];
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

Result<void> finish_volume(Volume& volume, const PlacedGeometry& placed, const std::string& label,
                           std::vector<std::string> notes) {
  static const char* kAxis[3] = {"x", "y", "z"};
  std::string mirrored;
  for (int w = 0; w < 3; ++w)
    if (placed.flip[std::size_t(w)]) mirrored += (mirrored.empty() ? "" : ",") + std::string(kAxis[w]);
  if (placed.permuted()) {
    VKVOL_ASSIGN(volume, reorder_axes(volume, placed));
    std::string order;
    for (int w = 0; w < 3; ++w) order += (w ? "," : "") + std::string("ijk").substr(std::size_t(placed.source_axis[std::size_t(w)]), 1);
    notes.push_back("file axes " + order + " along x,y,z");
  } else {
    for (int a = 0; a < 3; ++a)
      if (placed.flip[std::size_t(a)]) flip_axis(volume, a);
  }
  if (!mirrored.empty()) notes.push_back("flipped " + mirrored);
  if (placed.rotation_deg > 0.01) {
    std::ostringstream angle;
    angle.precision(2);
    angle << placed.rotation_deg;
    notes.push_back("rotated " + angle.str() + " degrees from the world axes, shown on the nearest axis-aligned grid");
  }
  if (const std::size_t bad = replace_non_finite(volume))
    notes.push_back("replaced " + std::to_string(bad) + " non-finite voxels");
  volume.anatomy = placed.anatomy;
  volume.description = make_description(label, notes);
  return {};
}

namespace {

Result<VoxelRegion> checked_region(const LoadOptions& options, glm::ivec3 dims, const std::string& name) {
  VKVOL_ASSIGN(const VoxelRegion r, options.region(dims));
  if (glm::any(glm::lessThan(r.first, glm::ivec3(0))) || glm::any(glm::greaterThan(r.end, dims)) ||
      glm::any(glm::lessThanEqual(r.end, r.first)))
    return make_error(ErrorCode::InvalidArgument, util::printable(name) + ": the region to load lies outside its " +
                                                      dims_string(dims) + " voxels");
  return r;
}

}  // namespace

Result<RegionRead> region_read(const PlacedGeometry& placed, const LoadOptions& options, const std::string& name) {
  RegionRead read{std::nullopt, placed};
  if (!options.region) return read;
  VKVOL_ASSIGN(const VoxelRegion world, checked_region(options, placed.dims, name));
  VoxelRegion file;
  for (int w = 0; w < 3; ++w) {
    const auto s = std::size_t(placed.source_axis[std::size_t(w)]);
    const int n = placed.dims[w];
    // A flipped axis runs backwards through the file.
    file.first[int(s)] = placed.flip[std::size_t(w)] ? n - world.end[w] : world.first[w];
    file.end[int(s)] = placed.flip[std::size_t(w)] ? n - world.first[w] : world.end[w];
  }
  read.file = file;
  read.placed.dims = world.end - world.first;
  read.placed.origin = placed.origin + glm::dvec3(world.first) * placed.spacing;
  return read;
}

Result<Volume> cut_region(Volume volume, const LoadOptions& options, const std::string& name) {
  if (!options.region) return volume;
  VKVOL_ASSIGN(const VoxelRegion r, checked_region(options, volume.dims(), name));
  const glm::ivec3 d = r.end - r.first;
  VKVOL_ASSIGN(Volume out, Volume::create(d, volume.type(), volume.spacing(),
                                          volume.origin() + glm::dvec3(r.first) * volume.spacing()));
  const std::size_t size = voxel_size_bytes(volume.type());
  const glm::ivec3 full = volume.dims();
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y) {
      const std::size_t src = ((std::size_t(z + r.first.z) * std::size_t(full.y) + std::size_t(y + r.first.y)) *
                                   std::size_t(full.x) + std::size_t(r.first.x)) * size;
      const std::size_t dst = ((std::size_t(z) * std::size_t(d.y) + std::size_t(y)) * std::size_t(d.x)) * size;
      std::memcpy(out.data() + dst, volume.data() + src, std::size_t(d.x) * size);
    }
  out.anatomy = volume.anatomy;
  out.description = volume.description;
  out.update_range();
  return out;
}

std::string make_description(const std::string& base, const std::vector<std::string>& notes) {
  std::string s = base;
  for (const auto& n : notes) s += ", " + n;
  return s;
}

}  // namespace vkvol::io
