#include "vkvol/volume.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>

namespace vkvol {

const char* to_string(VoxelType type) {
  switch (type) {
    case VoxelType::UInt8: return "uint8";
    case VoxelType::UInt16: return "uint16";
    case VoxelType::Int16: return "int16";
    case VoxelType::Float32: return "float32";
  }
  return "unknown";
}

std::size_t voxel_size_bytes(VoxelType type) {
  switch (type) {
    case VoxelType::UInt8: return 1;
    case VoxelType::UInt16:
    case VoxelType::Int16: return 2;
    case VoxelType::Float32: return 4;
  }
  return 0;
}

Result<Volume> Volume::create(glm::ivec3 dims, VoxelType type, glm::dvec3 spacing, glm::dvec3 origin) {
  if (dims.x < 1 || dims.y < 1 || dims.z < 1)
    return make_error(ErrorCode::InvalidArgument,
                      "volume dims must be positive, got " + std::to_string(dims.x) + "x" +
                          std::to_string(dims.y) + "x" + std::to_string(dims.z));
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(spacing[a]) || spacing[a] <= 0.0)
      return make_error(ErrorCode::InvalidArgument, "volume spacing must be finite and positive");
    if (!std::isfinite(origin[a]))
      return make_error(ErrorCode::InvalidArgument, "volume origin must be finite");
  }
  const std::uint64_t count = std::uint64_t(dims.x) * std::uint64_t(dims.y) * std::uint64_t(dims.z);
  const std::uint64_t bytes = count * voxel_size_bytes(type);
  // 16 GiB is far beyond any 3D texture; refusing here keeps a lying header from allocating.
  if (bytes > (std::uint64_t(16) << 30))
    return make_error(ErrorCode::DeviceLimit,
                      "volume of " + std::to_string(bytes) + " bytes exceeds the 16 GiB host limit");
  Volume v;
  v.dims_ = dims;
  v.spacing_ = spacing;
  v.origin_ = origin;
  v.type_ = type;
  v.data_.assign(static_cast<std::size_t>(bytes), std::byte{0});
  return v;
}

std::size_t Volume::voxel_count() const {
  return static_cast<std::size_t>(dims_.x) * dims_.y * dims_.z;
}

Box Volume::bounds() const {
  return Box{origin_, origin_ + glm::dvec3(dims_ - 1) * spacing_};
}

namespace {
std::size_t linear_index(glm::ivec3 d, int i, int j, int k) {
  if (i < 0 || j < 0 || k < 0 || i >= d.x || j >= d.y || k >= d.z)
    contract_violation("Volume voxel (" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) +
                       ") outside dims " + std::to_string(d.x) + "x" + std::to_string(d.y) + "x" +
                       std::to_string(d.z));
  return (static_cast<std::size_t>(k) * d.y + j) * d.x + i;
}
}  // namespace

double Volume::value(int i, int j, int k) const {
  const std::size_t n = linear_index(dims_, i, j, k);
  switch (type_) {
    case VoxelType::UInt8: return double(reinterpret_cast<const std::uint8_t*>(data_.data())[n]);
    case VoxelType::UInt16: return double(reinterpret_cast<const std::uint16_t*>(data_.data())[n]);
    case VoxelType::Int16: return double(reinterpret_cast<const std::int16_t*>(data_.data())[n]);
    case VoxelType::Float32: return double(reinterpret_cast<const float*>(data_.data())[n]);
  }
  return 0.0;
}

void Volume::set_value(int i, int j, int k, double v) {
  const std::size_t n = linear_index(dims_, i, j, k);
  switch (type_) {
    case VoxelType::UInt8:
      reinterpret_cast<std::uint8_t*>(data_.data())[n] =
          static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
      break;
    case VoxelType::UInt16:
      reinterpret_cast<std::uint16_t*>(data_.data())[n] =
          static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, 65535L));
      break;
    case VoxelType::Int16:
      reinterpret_cast<std::int16_t*>(data_.data())[n] =
          static_cast<std::int16_t>(std::clamp(std::lround(v), -32768L, 32767L));
      break;
    case VoxelType::Float32: reinterpret_cast<float*>(data_.data())[n] = static_cast<float>(v); break;
  }
  cache_.invalidate();
}

double Volume::sample_voxel(glm::dvec3 p) const {
  // Clamp to the sample grid like a clamp-to-edge texture whose texel centres are the voxels.
  double c[3];
  int i0[3], i1[3];
  for (int a = 0; a < 3; ++a) {
    const double hi = double(dims_[a] - 1);
    const double x = std::clamp(p[a], 0.0, hi);
    const double f = std::floor(x);
    i0[a] = static_cast<int>(f);
    i1[a] = std::min(i0[a] + 1, dims_[a] - 1);
    c[a] = x - f;
  }
  const double v000 = value(i0[0], i0[1], i0[2]), v100 = value(i1[0], i0[1], i0[2]);
  const double v010 = value(i0[0], i1[1], i0[2]), v110 = value(i1[0], i1[1], i0[2]);
  const double v001 = value(i0[0], i0[1], i1[2]), v101 = value(i1[0], i0[1], i1[2]);
  const double v011 = value(i0[0], i1[1], i1[2]), v111 = value(i1[0], i1[1], i1[2]);
  const double x00 = v000 + c[0] * (v100 - v000), x10 = v010 + c[0] * (v110 - v010);
  const double x01 = v001 + c[0] * (v101 - v001), x11 = v011 + c[0] * (v111 - v011);
  const double y0 = x00 + c[1] * (x10 - x00), y1 = x01 + c[1] * (x11 - x01);
  return y0 + c[2] * (y1 - y0);
}

Volume::Cache::Cache(const Cache& other) { *this = other; }

Volume::Cache& Volume::Cache::operator=(const Cache& other) {
  if (this == &other) return *this;
  std::scoped_lock lock(mutex, other.mutex);
  range_valid = other.range_valid;
  min = other.min;
  max = other.max;
  histogram = other.histogram;
  return *this;
}

Volume::Cache::Cache(Cache&& other) noexcept { *this = std::move(other); }

Volume::Cache& Volume::Cache::operator=(Cache&& other) noexcept {
  range_valid = other.range_valid;
  min = other.min;
  max = other.max;
  histogram = std::move(other.histogram);
  return *this;
}

void Volume::Cache::invalidate() {
  std::lock_guard lock(mutex);
  range_valid = false;
  histogram.reset();
}

void Volume::update_range() {
  cache_.invalidate();
  compute_range();
}

const Histogram& Volume::histogram() const {
  {
    std::lock_guard lock(cache_.mutex);
    if (cache_.histogram) return *cache_.histogram;
  }
  // Built outside the lock (it reads the range, which takes it); a racing thread may build its
  // own, and the first one stored is kept.
  auto built = std::make_shared<const Histogram>(Histogram::of(*this));
  std::lock_guard lock(cache_.mutex);
  if (!cache_.histogram) cache_.histogram = std::move(built);
  return *cache_.histogram;
}

void Volume::compute_range() const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const std::size_t n = voxel_count();
  for_each_value([&](double v) {
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  });
  if (n == 0) lo = hi = 0.0;
  std::lock_guard lock(cache_.mutex);
  cache_.min = lo;
  cache_.max = hi;
  cache_.range_valid = true;
}

double Volume::value_min() const {
  {
    std::lock_guard lock(cache_.mutex);
    if (cache_.range_valid) return cache_.min;
  }
  compute_range();
  std::lock_guard lock(cache_.mutex);
  return cache_.min;
}

double Volume::value_max() const {
  {
    std::lock_guard lock(cache_.mutex);
    if (cache_.range_valid) return cache_.max;
  }
  compute_range();
  std::lock_guard lock(cache_.mutex);
  return cache_.max;
}

}  // namespace vkvol
