#include "io/payload.h"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <vector>

#include "io/loader_common.h"
#include "util/text.h"

namespace vkvol::io {
namespace {

constexpr std::size_t kChunkBytes = 1u << 20;

// Above this ratio of declared to compressed bytes, the stream is inflated once without keeping
// the output before the volume is allocated: real volumes compress less, and a lying header
// then costs a pass over a small file instead of a large allocation.
constexpr std::uint64_t kTrustedExpansion = 16;

template <class T>
double load(const std::byte* p, bool swap) {
  std::byte b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return double(v);
}

Error parse_error(const std::string& name, const std::string& what) {
  return make_error(ErrorCode::Parse, util::printable(name) + ": " + what);
}

}  // namespace

std::size_t sample_size(SampleType type) {
  switch (type) {
    case SampleType::Int8:
    case SampleType::UInt8: return 1;
    case SampleType::Int16:
    case SampleType::UInt16: return 2;
    case SampleType::Int32:
    case SampleType::UInt32:
    case SampleType::Float32: return 4;
    case SampleType::Int64:
    case SampleType::UInt64:
    case SampleType::Float64: return 8;
  }
  return 1;
}

const char* to_string(SampleType type) {
  switch (type) {
    case SampleType::Int8: return "int8";
    case SampleType::UInt8: return "uint8";
    case SampleType::Int16: return "int16";
    case SampleType::UInt16: return "uint16";
    case SampleType::Int32: return "int32";
    case SampleType::UInt32: return "uint32";
    case SampleType::Int64: return "int64";
    case SampleType::UInt64: return "uint64";
    case SampleType::Float32: return "float32";
    case SampleType::Float64: return "float64";
  }
  return "unknown";
}

VoxelType storage_type(SampleType type) {
  switch (type) {
    case SampleType::UInt8: return VoxelType::UInt8;
    case SampleType::UInt16: return VoxelType::UInt16;
    case SampleType::Int16: return VoxelType::Int16;
    default: return VoxelType::Float32;
  }
}

SampleDecoder::SampleDecoder(Volume& volume, SampleType type, int components, int component, bool big_endian)
    : volume_(volume),
      type_(type),
      size_(sample_size(type)),
      components_(std::uint64_t(std::max(components, 1))),
      component_(std::uint64_t(std::max(component, 0))),
      swap_(big_endian != (std::endian::native == std::endian::big)),
      expected_(std::uint64_t(volume.voxel_count()) * components_) {}

SampleDecoder::SampleDecoder(Volume& volume, SampleType type, int components, int component, bool big_endian,
                             glm::ivec3 file_dims, const VoxelRegion& region)
    : SampleDecoder(volume, type, components, component, big_endian) {
  region_ = region;
  file_dims_ = file_dims;
  expected_ = std::uint64_t(file_dims.x) * std::uint64_t(file_dims.y) * std::uint64_t(file_dims.z) * components_;
}

void SampleDecoder::store(double v) {
  const std::uint64_t sample = samples_++;
  if (sample % components_ != component_) return;
  std::size_t i = std::size_t(sample / components_);
  if (region_) {
    const std::uint64_t dx = std::uint64_t(file_dims_.x), dy = std::uint64_t(file_dims_.y);
    const glm::ivec3 at(int(i % dx), int(i / dx % dy), int(i / (dx * dy)));
    if (glm::any(glm::lessThan(at, region_->first)) || glm::any(glm::greaterThanEqual(at, region_->end))) return;
    const glm::ivec3 r = region_->end - region_->first, q = at - region_->first;
    i = (std::size_t(q.z) * std::size_t(r.y) + std::size_t(q.y)) * std::size_t(r.x) + std::size_t(q.x);
  }
  std::byte* dst = volume_.data();
  switch (volume_.type()) {
    // Binary samples of these types are exact integers; ASCII text is rounded to the nearest.
    case VoxelType::UInt8: reinterpret_cast<std::uint8_t*>(dst)[i] = std::uint8_t(std::lround(std::clamp(v, 0.0, 255.0))); break;
    case VoxelType::UInt16:
      reinterpret_cast<std::uint16_t*>(dst)[i] = std::uint16_t(std::lround(std::clamp(v, 0.0, 65535.0)));
      break;
    case VoxelType::Int16:
      reinterpret_cast<std::int16_t*>(dst)[i] = std::int16_t(std::lround(std::clamp(v, -32768.0, 32767.0)));
      break;
    case VoxelType::Float32: reinterpret_cast<float*>(dst)[i] = to_float(v); break;
  }
}

void SampleDecoder::decode_one(const std::byte* p) {
  switch (type_) {
    case SampleType::Int8: store(load<std::int8_t>(p, false)); break;
    case SampleType::UInt8: store(load<std::uint8_t>(p, false)); break;
    case SampleType::Int16: store(load<std::int16_t>(p, swap_)); break;
    case SampleType::UInt16: store(load<std::uint16_t>(p, swap_)); break;
    case SampleType::Int32: store(load<std::int32_t>(p, swap_)); break;
    case SampleType::UInt32: store(load<std::uint32_t>(p, swap_)); break;
    case SampleType::Int64: store(load<std::int64_t>(p, swap_)); break;
    case SampleType::UInt64: store(load<std::uint64_t>(p, swap_)); break;
    case SampleType::Float32: store(load<float>(p, swap_)); break;
    case SampleType::Float64: store(load<double>(p, swap_)); break;
  }
}

void SampleDecoder::feed(std::span<const std::byte> bytes) {
  std::size_t at = 0;
  if (partial_size_ > 0) {  // a sample split across two chunks
    const std::size_t take = std::min(size_ - partial_size_, bytes.size());
    std::memcpy(partial_ + partial_size_, bytes.data(), take);
    partial_size_ += take;
    at = take;
    if (partial_size_ < size_) return;
    if (samples_ < expected_) decode_one(partial_);
    partial_size_ = 0;
  }
  for (; at + size_ <= bytes.size() && samples_ < expected_; at += size_) decode_one(bytes.data() + at);
  if (samples_ < expected_ && at < bytes.size()) {
    partial_size_ = bytes.size() - at;
    std::memcpy(partial_, bytes.data() + at, partial_size_);
  }
}

void SampleDecoder::feed_value(double value) {
  if (samples_ < expected_) store(value);
}

std::uint64_t max_inflated_bytes(std::uint64_t compressed_bytes) {
  // 1032:1 is deflate's limit (258-byte matches from 2-bit codes); the constant covers headers.
  return compressed_bytes > (~0ull - 4096) / 1032 ? ~0ull : compressed_bytes * 1032 + 4096;
}

Result<void> inflate_exactly(const util::InputFile& file, std::uint64_t offset, std::uint64_t length,
                             std::uint64_t expected, const std::function<void(std::span<const std::byte>)>& sink) {
  const std::string name = util::printable(file.path());
  z_stream z{};
  // 15 + 32: a zlib or a gzip header, detected from the stream itself.
  if (inflateInit2(&z, 15 + 32) != Z_OK) return make_error(ErrorCode::Internal, "zlib: inflateInit2 failed");
  // Buffers no larger than the work: a header read inflates a few hundred bytes.
  std::vector<std::byte> in(std::size_t(std::clamp<std::uint64_t>(length, 1, kChunkBytes))),
      out(std::size_t(std::clamp<std::uint64_t>(expected, 1, kChunkBytes)));
  std::uint64_t read = 0, produced = 0;
  Result<void> result;
  bool stream_end = false;
  while (produced < expected) {
    if (z.avail_in == 0) {
      if (read >= length) break;
      const std::size_t want = std::size_t(std::min<std::uint64_t>(in.size(), length - read));
      auto got = file.read_some(offset + read, std::span(in).first(want));
      if (!got.ok()) {
        result = got.error();
        break;
      }
      if (*got == 0) break;
      read += *got;
      z.next_in = reinterpret_cast<Bytef*>(in.data());
      z.avail_in = uInt(*got);
    }
    if (stream_end) {
      // Another gzip member follows the one that ended.
      if (inflateReset(&z) != Z_OK) break;
      stream_end = false;
    }
    const std::size_t room = std::size_t(std::min<std::uint64_t>(out.size(), expected - produced));
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = uInt(room);
    const int rc = inflate(&z, Z_NO_FLUSH);
    const std::size_t n = room - z.avail_out;
    if (n > 0) {
      if (sink) sink(std::span<const std::byte>(out.data(), n));
      produced += n;
    }
    if (rc == Z_STREAM_END) {
      stream_end = true;
      if (z.avail_in == 0 && read >= length) break;
    } else if (rc == Z_BUF_ERROR && n == 0 && z.avail_in == 0) {
      continue;  // needs more input
    } else if (rc != Z_OK) {
      result = parse_error(name, std::string("corrupt compressed data (zlib: ") + (z.msg ? z.msg : "error " + std::to_string(rc)) + ")");
      break;
    }
  }
  inflateEnd(&z);
  if (!result.ok()) return result;
  if (produced < expected)
    return parse_error(name, "compressed data ends after " + std::to_string(produced) + " of the " +
                                 std::to_string(expected) + " bytes the header declares");
  return {};
}

Result<void> decode_ascii(std::string_view text, double scale, SampleDecoder& decoder, const std::string& name) {
  const char* p = text.data();
  const char* end = p + text.size();
  auto separator = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',' || c == '\f' || c == '\v'; };
  while (decoder.samples_decoded() < decoder.samples_expected()) {
    while (p < end && separator(*p)) ++p;
    if (p == end) break;
    double v = 0.0;
    const char* start = p + (*p == '+' ? 1 : 0);
    const auto [next, ec] = std::from_chars(start, end, v);
    if (ec != std::errc() || (next < end && !separator(*next))) {
      const char* stop = p;
      while (stop < end && !separator(*stop) && stop - p < 32) ++stop;
      return parse_error(name, "ASCII data: '" + util::printable(std::string_view(p, std::size_t(stop - p))) +
                                   "' (value " + std::to_string(decoder.samples_decoded() + 1) + ") is not a number");
    }
    decoder.feed_value(v * scale);
    p = next;
  }
  if (decoder.samples_decoded() < decoder.samples_expected())
    return parse_error(name, "truncated data, expected " + std::to_string(decoder.samples_expected()) +
                                 " values, got " + std::to_string(decoder.samples_decoded()));
  return {};
}

namespace {

Result<std::uint64_t> payload_values(const PayloadLayout& layout, const std::string& name) {
  const glm::ivec3 d = layout.dims;
  if (d.x < 1 || d.y < 1 || d.z < 1) return parse_error(name, "dims must be positive, got " + dims_string(d));
  if (layout.components < 1 || layout.component < 0 || layout.component >= layout.components)
    return make_error(ErrorCode::InvalidArgument, util::printable(name) + ": component " +
                                                      std::to_string(layout.component) + " of " +
                                                      std::to_string(layout.components) + " does not exist");
  const std::uint64_t voxels = std::uint64_t(d.x) * std::uint64_t(d.y) * std::uint64_t(d.z);
  if (voxels > kMaxVoxels)
    return make_error(ErrorCode::DeviceLimit, util::printable(name) + ": " + dims_string(d) +
                                                  " voxels exceed the host limit of " + std::to_string(kMaxVoxels));
  return voxels * std::uint64_t(layout.components);
}

Result<Volume> allocate(const PayloadLayout& layout, glm::dvec3 spacing = glm::dvec3(1.0),
                        glm::dvec3 origin = glm::dvec3(0.0)) {
  const glm::ivec3 dims = layout.region ? layout.region->end - layout.region->first : layout.dims;
  return Volume::create(dims, storage_type(layout.type), spacing, origin);
}

// The decoder for `layout` into `volume`: all voxels, or the layout's region of them.
SampleDecoder decoder_for(Volume& volume, const PayloadLayout& layout) {
  if (!layout.region) return SampleDecoder(volume, layout.type, layout.components, layout.component, layout.big_endian);
  return SampleDecoder(volume, layout.type, layout.components, layout.component, layout.big_endian, layout.dims,
                       *layout.region);
}

}  // namespace

Result<Volume> read_payload(const util::InputFile& file, const PayloadLayout& layout, glm::dvec3 spacing,
                            glm::dvec3 origin) {
  const std::string name = file.path();
  VKVOL_ASSIGN(const std::uint64_t values, payload_values(layout, name));
  const std::uint64_t bytes = values * sample_size(layout.type);
  const std::uint64_t available = file.size() > layout.offset ? file.size() - layout.offset : 0;
  const std::uint64_t length = std::min(layout.length.value_or(available), available);

  switch (layout.encoding) {
    case PayloadEncoding::Raw: {
      if (length < bytes)
        return parse_error(name, "truncated data, expected " + std::to_string(values) + " values, got " +
                                     std::to_string(length / sample_size(layout.type)));
      VKVOL_ASSIGN(Volume volume, allocate(layout, spacing, origin));
      SampleDecoder decoder = decoder_for(volume, layout);
      // A region reads only the z slab that holds it.
      std::uint64_t done = 0, end = bytes;
      if (layout.region) {
        const std::uint64_t slice = bytes / std::uint64_t(layout.dims.z);
        done = slice * std::uint64_t(layout.region->first.z), end = slice * std::uint64_t(layout.region->end.z);
        decoder.start_at(done / sample_size(layout.type));
      }
      std::vector<std::byte> chunk(std::size_t(std::min<std::uint64_t>(kChunkBytes, std::max<std::uint64_t>(end - done, 1))));
      while (done < end) {
        const std::size_t n = std::size_t(std::min<std::uint64_t>(chunk.size(), end - done));
        VKVOL_TRY(file.read_exact(layout.offset + done, std::span(chunk).first(n)));
        decoder.feed(std::span(chunk).first(n));
        done += n;
      }
      volume.update_range();
      return volume;
    }
    case PayloadEncoding::Ascii: {
      // Every value takes at least one character and one separator (but the last).
      if (values > length / 2 + 1)
        return parse_error(name, "truncated data, expected " + std::to_string(values) + " ASCII values, the file's " +
                                     std::to_string(length) + " bytes of data cannot hold them");
      VKVOL_ASSIGN(const std::string text, file.read_text(layout.offset, length));
      VKVOL_ASSIGN(Volume volume, allocate(layout, spacing, origin));
      SampleDecoder decoder = decoder_for(volume, layout);
      VKVOL_TRY(decode_ascii(text, layout.ascii_scale, decoder, name));
      volume.update_range();
      return volume;
    }
    case PayloadEncoding::Deflate: {
      if (bytes > max_inflated_bytes(length))
        return parse_error(name, "declares " + std::to_string(bytes) + " bytes of data but holds only " +
                                     std::to_string(length) +
                                     " compressed bytes (deflate cannot expand more than 1032:1)");
      if (bytes > kTrustedExpansion * length) VKVOL_TRY(inflate_exactly(file, layout.offset, length, bytes, nullptr));
      VKVOL_ASSIGN(Volume volume, allocate(layout, spacing, origin));
      SampleDecoder decoder = decoder_for(volume, layout);
      VKVOL_TRY(inflate_exactly(file, layout.offset, length, bytes,
                                [&](std::span<const std::byte> chunk) { decoder.feed(chunk); }));
      volume.update_range();
      return volume;
    }
  }
  return make_error(ErrorCode::Internal, "unknown payload encoding");
}

Result<Volume> decode_payload_bytes(std::span<const std::byte> bytes, const PayloadLayout& layout,
                                    glm::dvec3 spacing, glm::dvec3 origin, const std::string& name) {
  VKVOL_ASSIGN(const std::uint64_t values, payload_values(layout, name));
  const std::uint64_t need = values * sample_size(layout.type);
  const std::uint64_t available = bytes.size() > layout.offset ? bytes.size() - layout.offset : 0;
  if (layout.encoding != PayloadEncoding::Raw)
    return make_error(ErrorCode::Internal, "decode_payload_bytes reads raw samples only");
  if (available < need)
    return parse_error(name, "truncated data, expected " + std::to_string(need) + " bytes, got " +
                                 std::to_string(available));
  VKVOL_ASSIGN(Volume volume, allocate(layout, spacing, origin));
  SampleDecoder decoder = decoder_for(volume, layout);
  decoder.feed(bytes.subspan(std::size_t(layout.offset), std::size_t(need)));
  volume.update_range();
  return volume;
}

}  // namespace vkvol::io
