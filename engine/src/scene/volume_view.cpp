#include "vkvol/volume_view.h"

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "scene/voxel_rows.h"

namespace vkvol {

const char* to_string(ElementType type) {
  switch (type) {
    case ElementType::Int8: return "int8";
    case ElementType::UInt8: return "uint8";
    case ElementType::Int16: return "int16";
    case ElementType::UInt16: return "uint16";
    case ElementType::Int32: return "int32";
    case ElementType::UInt32: return "uint32";
    case ElementType::Float16: return "half";
    case ElementType::Float32: return "float32";
    case ElementType::Float64: return "float64";
  }
  return "unknown";
}

std::size_t element_size_bytes(ElementType type) {
  switch (type) {
    case ElementType::Int8:
    case ElementType::UInt8: return 1;
    case ElementType::Int16:
    case ElementType::UInt16:
    case ElementType::Float16: return 2;
    case ElementType::Int32:
    case ElementType::UInt32:
    case ElementType::Float32: return 4;
    case ElementType::Float64: return 8;
  }
  return 0;
}

namespace {

ElementType element_type(VoxelType type) {
  switch (type) {
    case VoxelType::UInt8: return ElementType::UInt8;
    case VoxelType::UInt16: return ElementType::UInt16;
    case VoxelType::Int16: return ElementType::Int16;
    case VoxelType::Float32: return ElementType::Float32;
  }
  return ElementType::Float32;
}

std::string dims_text(glm::ivec3 d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

}  // namespace

VolumeView::VolumeView(const Volume& volume)
    : data(volume.data()),
      type(element_type(volume.type())),
      dims(volume.dims()),
      spacing(volume.spacing()),
      origin(volume.origin()),
      anatomy(volume.anatomy) {
  // A default-constructed Volume has no storage: the view then has null data and validate() says so.
  if (volume.size_bytes() == 0) data = nullptr;
}

Result<void> VolumeView::validate() const {
  auto bad = [](const std::string& what) { return make_error(ErrorCode::InvalidArgument, "volume view: " + what); };
  if (element_size_bytes(type) == 0) return bad("type " + std::to_string(int(type)) + " is not an ElementType");
  if (!data) return bad("data is null (the volume holds no voxels)");
  if (dims.x < 1 || dims.y < 1 || dims.z < 1) return bad("dims must be positive, got " + dims_text(dims));
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(spacing[a]) || spacing[a] <= 0.0)
      return bad(std::string("spacing.") + "xyz"[a] + " must be finite and positive");
    if (!std::isfinite(origin[a])) return bad(std::string("origin.") + "xyz"[a] + " must be finite");
  }
  // 2^40 voxels is far beyond any 3D texture; refusing here keeps the products below exact.
  const double voxels = double(dims.x) * double(dims.y) * double(dims.z);
  if (voxels > std::ldexp(1.0, 40)) return bad("dims " + dims_text(dims) + " hold more than 2^40 voxels");
  return {};
}

std::size_t VolumeView::voxel_count() const {
  if (dims.x < 1 || dims.y < 1 || dims.z < 1) return 0;
  return std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z);
}

Box VolumeView::bounds() const { return Box{origin, origin + glm::dvec3(dims - 1) * spacing}; }

std::array<std::int64_t, 3> VolumeView::effective_strides() const {
  if (strides[0] != 0 || strides[1] != 0 || strides[2] != 0) return strides;
  const auto e = std::int64_t(element_size_bytes(type));
  return {e, e * dims.x, e * dims.x * dims.y};
}

namespace {

// Row (j, k) of the view as doubles, as stored (no replacement of non-finite values).
template <class T>
void read_elements(const std::byte* row, std::int64_t stride, int n, double* out) {
  for (int i = 0; i < n; ++i) {
    T v;
    std::memcpy(&v, row + std::int64_t(i) * stride, sizeof(T));
    if constexpr (std::is_same_v<T, std::uint16_t>)
      out[i] = double(glm::unpackHalf1x16(v));  // only Float16 is read as raw 16-bit patterns
    else
      out[i] = double(v);
  }
}

void read_raw_row(const VolumeView& view, const std::array<std::int64_t, 3>& strides, int j, int k, double* out) {
  const auto* row = static_cast<const std::byte*>(view.data) + std::int64_t(j) * strides[1] + std::int64_t(k) * strides[2];
  const int n = view.dims.x;
  switch (view.type) {
    case ElementType::Int8: return read_elements<std::int8_t>(row, strides[0], n, out);
    case ElementType::UInt8: return read_elements<std::uint8_t>(row, strides[0], n, out);
    case ElementType::Int16: return read_elements<std::int16_t>(row, strides[0], n, out);
    case ElementType::UInt16: {
      // Not read_elements<uint16_t>: that instantiation decodes half floats.
      for (int i = 0; i < n; ++i) {
        std::uint16_t v;
        std::memcpy(&v, row + std::int64_t(i) * strides[0], sizeof v);
        out[i] = double(v);
      }
      return;
    }
    case ElementType::Int32: return read_elements<std::int32_t>(row, strides[0], n, out);
    case ElementType::UInt32: return read_elements<std::uint32_t>(row, strides[0], n, out);
    case ElementType::Float16: return read_elements<std::uint16_t>(row, strides[0], n, out);
    case ElementType::Float32: return read_elements<float>(row, strides[0], n, out);
    case ElementType::Float64: {
      // The texture holds floats: doubles beyond their range read as ±FLT_MAX, so the range the
      // engine computes is the one the texture has.
      read_elements<double>(row, strides[0], n, out);
      constexpr double kMax = std::numeric_limits<float>::max();
      for (int i = 0; i < n; ++i)
        if (std::isfinite(out[i])) out[i] = std::clamp(out[i], -kMax, kMax);
      return;
    }
  }
}

bool floating(ElementType t) { return t == ElementType::Float16 || t == ElementType::Float32 || t == ElementType::Float64; }

}  // namespace

VoxelRows::VoxelRows(const VolumeView& view) : view_(view), strides_(view.effective_strides()) {
  std::vector<double> row(std::size_t(view.dims.x));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int k = 0; k < view.dims.z; ++k)
    for (int j = 0; j < view.dims.y; ++j) {
      read_raw_row(view, strides_, j, k, row.data());
      for (double v : row) {
        if (!std::isfinite(v)) {
          had_non_finite_ = true;
          continue;
        }
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  if (lo <= hi) range_ = {lo, hi};
}

Result<Volume> to_float_volume(const VolumeView& view) {
  VKVOL_TRY(view.validate());
  VKVOL_ASSIGN(Volume volume, Volume::create(view.dims, VoxelType::Float32, view.spacing, view.origin));
  volume.anatomy = view.anatomy;
  const VoxelRows rows(view);
  std::vector<double> row(std::size_t(view.dims.x));
  auto* out = reinterpret_cast<float*>(volume.data());
  for (int k = 0; k < view.dims.z; ++k)
    for (int j = 0; j < view.dims.y; ++j) {
      rows.read(j, k, row.data());
      for (double v : row) *out++ = float(v);
    }
  volume.update_range();
  return volume;
}

void VoxelRows::read(int j, int k, double* out) const {
  read_raw_row(view_, strides_, j, k, out);
  if (!had_non_finite_ || !floating(view_.type)) return;
  for (int i = 0; i < view_.dims.x; ++i)
    if (!std::isfinite(out[i])) out[i] = out[i] == std::numeric_limits<double>::infinity() ? range_.max : range_.min;
}

}  // namespace vkvol
