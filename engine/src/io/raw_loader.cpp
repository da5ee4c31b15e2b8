#include "io/raw_loader.h"

#include <array>
#include <filesystem>
#include <string_view>
#include <vector>

#include "io/loader_common.h"
#include "io/payload.h"
#include "util/file_input.h"

namespace vkvol::io {
namespace {

struct RawType {
  std::string_view name;
  SampleType type;
};
constexpr std::array<RawType, 8> kRawTypes{{{"uint8", SampleType::UInt8},
                                           {"int8", SampleType::Int8},
                                           {"uint16", SampleType::UInt16},
                                           {"int16", SampleType::Int16},
                                           {"uint32", SampleType::UInt32},
                                           {"int32", SampleType::Int32},
                                           {"float32", SampleType::Float32},
                                           {"float64", SampleType::Float64}}};

std::string type_list() {
  std::string list;
  for (const auto& t : kRawTypes) list += (list.empty() ? "" : ", ") + std::string(t.name);
  return list;
}

const RawType* find_type(std::string_view name) {
  for (const auto& t : kRawTypes)
    if (t.name == name) return &t;
  return nullptr;
}

Error size_mismatch(const std::string& name, std::uint64_t actual, std::uint64_t expected,
                    const RawLayout& layout) {
  return make_error(ErrorCode::Parse,
                    name + ": raw file is " + std::to_string(actual) + " bytes, expected " +
                        std::to_string(expected) + " (" + std::to_string(layout.header_bytes) +
                        " header + " + dims_string(layout.dims) + " " + layout.type + ")");
}

PayloadLayout payload_layout(const RawLayout& layout) {
  PayloadLayout p;
  p.dims = layout.dims;
  p.type = find_type(layout.type)->type;
  p.big_endian = layout.big_endian;
  p.offset = layout.header_bytes;
  return p;
}

std::string label(const std::string& name, const RawLayout& layout) {
  const bool multibyte = layout.type != "uint8" && layout.type != "int8";
  return std::filesystem::path(name).filename().string() + " (raw " + layout.type +
         (layout.big_endian && multibyte ? " big-endian" : "") + ")";
}

}  // namespace

}  // namespace vkvol::io

namespace vkvol {

std::span<const std::string_view> raw_sample_types() {
  static const auto names = [] {
    std::array<std::string_view, io::kRawTypes.size()> n;
    for (std::size_t i = 0; i < n.size(); ++i) n[i] = io::kRawTypes[i].name;
    return n;
  }();
  return names;
}

}  // namespace vkvol

namespace vkvol::io {

Result<std::uint64_t> raw_file_bytes(const RawLayout& layout, const std::string& name) {
  const glm::ivec3 d = layout.dims;
  if (d.x < 1 || d.y < 1 || d.z < 1)
    return make_error(ErrorCode::InvalidArgument,
                      name + ": raw dims must be positive, got " + dims_string(d));
  const RawType* type = find_type(layout.type);
  if (!type)
    return make_error(ErrorCode::InvalidArgument,
                      name + ": unknown raw type '" + layout.type +
                          "'; expected one of " + type_list());
  std::uint64_t voxels = 0, bytes = 0, total = 0;
  if (__builtin_mul_overflow(std::uint64_t(d.x), std::uint64_t(d.y), &voxels) ||
      __builtin_mul_overflow(voxels, std::uint64_t(d.z), &voxels) ||
      __builtin_mul_overflow(voxels, std::uint64_t(sample_size(type->type)), &bytes) ||
      __builtin_add_overflow(bytes, layout.header_bytes, &total))
    return make_error(ErrorCode::InvalidArgument,
                      name + ": raw layout " + dims_string(d) + " " + layout.type + " is too large");
  return total;
}

// The raw geometry: negative spacing flips the axis and keeps the world box.
Result<PlacedGeometry> place_raw(const RawLayout& layout, const std::string& name) {
  SourceGeometry source;
  source.dims = layout.dims;
  source.spacing = layout.spacing;
  source.origin = layout.origin;
  return place_axis_aligned(source, name);
}

Result<Volume> parse_raw_volume(std::span<const std::byte> bytes, const RawLayout& layout,
                                const std::string& name) {
  VKVOL_ASSIGN(const std::uint64_t expected, raw_file_bytes(layout, name));
  if (std::uint64_t(bytes.size()) != expected) return size_mismatch(name, bytes.size(), expected, layout);
  VKVOL_ASSIGN(const PlacedGeometry placed, place_raw(layout, name));
  VKVOL_ASSIGN(Volume volume,
               decode_payload_bytes(bytes, payload_layout(layout), placed.spacing, placed.origin, name));
  VKVOL_TRY(finish_volume(volume, placed, label(name, layout), {}));
  return volume;
}

Result<Volume> load_raw_volume(const std::string& path, const RawLayout& layout, const LoadOptions& options) {
  VKVOL_ASSIGN(const std::uint64_t expected, raw_file_bytes(layout, path));
  VKVOL_ASSIGN(const util::InputFile file, util::InputFile::open(path, "volume"));
  // Checking before reading keeps a wrong layout from reading a huge file for nothing.
  if (file.size() != expected) return size_mismatch(path, file.size(), expected, layout);
  VKVOL_ASSIGN(const PlacedGeometry whole, place_raw(layout, path));
  VKVOL_ASSIGN(const RegionRead part, region_read(whole, options, path));
  PayloadLayout payload = payload_layout(layout);
  payload.region = part.file;
  VKVOL_ASSIGN(Volume volume, read_payload(file, payload, part.placed.spacing, part.placed.origin));
  VKVOL_TRY(finish_volume(volume, part.placed, label(path, layout), {}));
  return volume;
}

}  // namespace vkvol::io
