#include "io/raw_loader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <vector>

#include "io/loader_common.h"

namespace vkvol::io {
namespace {

struct RawType {
  std::string_view name;
  std::size_t size;
};
constexpr std::array<RawType, 8> kRawTypes{{{"uint8", 1}, {"int8", 1}, {"uint16", 2}, {"int16", 2},
                                           {"uint32", 4}, {"int32", 4}, {"float32", 4}, {"float64", 8}}};

const RawType* find_type(std::string_view name) {
  for (const auto& t : kRawTypes)
    if (t.name == name) return &t;
  return nullptr;
}

template <class T>
T load_scalar(const std::byte* p, bool swap) {
  std::array<std::byte, sizeof(T)> b;
  std::memcpy(b.data(), p, sizeof(T));
  if (swap) std::reverse(b.begin(), b.end());
  T v;
  std::memcpy(&v, b.data(), sizeof(T));
  return v;
}

template <class Src, class Dst>
void decode(const std::byte* src, std::size_t n, bool swap, std::byte* dst_bytes) {
  Dst* dst = reinterpret_cast<Dst*>(dst_bytes);
  for (std::size_t i = 0; i < n; ++i) {
    const Src v = load_scalar<Src>(src + i * sizeof(Src), swap);
    if constexpr (std::is_same_v<Dst, float>)
      dst[i] = to_float(double(v));
    else
      dst[i] = v;
  }
}

Error size_mismatch(const std::string& name, std::uint64_t actual, std::uint64_t expected,
                    const RawLayout& layout) {
  return make_error(ErrorCode::Parse,
                    name + ": raw file is " + std::to_string(actual) + " bytes, expected " +
                        std::to_string(expected) + " (" + std::to_string(layout.header_bytes) +
                        " header + " + dims_string(layout.dims) + " " + layout.type + ")");
}

}  // namespace

Result<std::uint64_t> raw_file_bytes(const RawLayout& layout, const std::string& name) {
  const glm::ivec3 d = layout.dims;
  if (d.x < 1 || d.y < 1 || d.z < 1)
    return make_error(ErrorCode::InvalidArgument,
                      name + ": raw dims must be positive, got " + dims_string(d));
  const RawType* type = find_type(layout.type);
  if (!type)
    return make_error(ErrorCode::InvalidArgument,
                      name + ": unknown raw type '" + layout.type +
                          "'; expected uint8, int8, uint16, int16, uint32, int32, float32 or float64");
  std::uint64_t voxels = 0, bytes = 0, total = 0;
  if (__builtin_mul_overflow(std::uint64_t(d.x), std::uint64_t(d.y), &voxels) ||
      __builtin_mul_overflow(voxels, std::uint64_t(d.z), &voxels) ||
      __builtin_mul_overflow(voxels, std::uint64_t(type->size), &bytes) ||
      __builtin_add_overflow(bytes, layout.header_bytes, &total))
    return make_error(ErrorCode::InvalidArgument,
                      name + ": raw layout " + dims_string(d) + " " + layout.type + " is too large");
  return total;
}

Result<Volume> parse_raw_volume(std::span<const std::byte> bytes, const RawLayout& layout,
                                const std::string& name) {
  VKVOL_ASSIGN(const std::uint64_t expected, raw_file_bytes(layout, name));
  if (std::uint64_t(bytes.size()) != expected)
    return size_mismatch(name, bytes.size(), expected, layout);
  if (std::uint64_t(layout.dims.x) * std::uint64_t(layout.dims.y) * std::uint64_t(layout.dims.z) >
      kMaxVoxels)
    return make_error(ErrorCode::DeviceLimit,
                      name + ": " + dims_string(layout.dims) + " voxels exceed the host limit");
  SourceGeometry source;
  source.dims = layout.dims;
  source.spacing = layout.spacing;
  source.origin = layout.origin;
  VKVOL_ASSIGN(const PlacedGeometry placed, place_axis_aligned(source, name));

  const std::string_view t = layout.type;
  const VoxelType out = t == "uint8"    ? VoxelType::UInt8
                        : t == "uint16" ? VoxelType::UInt16
                        : t == "int16"  ? VoxelType::Int16
                                        : VoxelType::Float32;
  VKVOL_ASSIGN(Volume volume, Volume::create(layout.dims, out, placed.spacing, placed.origin));

  const bool swap = layout.big_endian != (std::endian::native == std::endian::big);
  const std::byte* src = bytes.data() + layout.header_bytes;
  const std::size_t n = volume.voxel_count();
  std::byte* dst = volume.data();
  if (t == "uint8") decode<std::uint8_t, std::uint8_t>(src, n, swap, dst);
  else if (t == "int8") decode<std::int8_t, float>(src, n, swap, dst);
  else if (t == "uint16") decode<std::uint16_t, std::uint16_t>(src, n, swap, dst);
  else if (t == "int16") decode<std::int16_t, std::int16_t>(src, n, swap, dst);
  else if (t == "uint32") decode<std::uint32_t, float>(src, n, swap, dst);
  else if (t == "int32") decode<std::int32_t, float>(src, n, swap, dst);
  else if (t == "float32") decode<float, float>(src, n, swap, dst);
  else decode<double, float>(src, n, swap, dst);
  volume.update_range();

  std::vector<std::string> notes = apply_flips(volume, placed);
  if (const std::size_t bad = replace_non_finite(volume))
    notes.push_back("replaced " + std::to_string(bad) + " non-finite voxels");
  const std::string file = std::filesystem::path(name).filename().string();
  volume.description = make_description(
      file + " (raw " + layout.type + (layout.big_endian && (t != "uint8" && t != "int8") ? " big-endian" : "") +
          ")",
      notes);
  return volume;
}

Result<Volume> load_raw_volume(const std::string& path, const RawLayout& layout) {
  VKVOL_ASSIGN(const std::uint64_t expected, raw_file_bytes(layout, path));
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(ErrorCode::Io, "cannot open " + path + ": " + std::strerror(errno));
  std::error_code ec;
  const std::uint64_t actual = std::filesystem::file_size(path, ec);
  if (ec) return make_error(ErrorCode::Io, "cannot open " + path + ": " + ec.message());
  // Checking before reading keeps a wrong layout from reading a huge file for nothing.
  if (actual != expected)
    return size_mismatch(path, actual, expected, layout);
  if (actual > (std::uint64_t(16) << 30))
    return make_error(ErrorCode::DeviceLimit, path + ": raw file exceeds the 16 GiB host limit");
  std::vector<std::byte> bytes(static_cast<std::size_t>(actual));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (std::uint64_t(in.gcount()) != actual)
    return make_error(ErrorCode::Io, "cannot read " + path + ": short read");
  return parse_raw_volume(bytes, layout, path);
}

}  // namespace vkvol::io
