// The voxel payload of a volume file, read and decoded the same way for every format vkvol parses
// itself (NRRD, MetaImage, raw): typed samples, raw, ASCII or zlib/gzip-compressed, possibly
// interleaved components, either byte order. What the file declares is checked against what it
// holds *before* the volume is allocated, so a small file cannot make vkvol allocate gigabytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "util/file_input.h"
#include "vkvol/volume_io.h"
#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol::io {

enum class SampleType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

std::size_t sample_size(SampleType type);
const char* to_string(SampleType type);
// How samples are kept: uint8, uint16 and int16 as they are, every other type as Float32.
VoxelType storage_type(SampleType type);

enum class PayloadEncoding { Raw, Ascii, Deflate };  // Deflate: a zlib or gzip stream

// Where the samples are and how to read them.
struct PayloadLayout {
  glm::ivec3 dims{0};
  SampleType type = SampleType::UInt8;
  int components = 1;   // interleaved samples per voxel
  int component = 0;    // the one kept
  bool big_endian = false;
  PayloadEncoding encoding = PayloadEncoding::Raw;
  // Keep only these voxels (file axes, [first, end)); the volume decoded into has their dims.
  std::optional<VoxelRegion> region;
  std::uint64_t offset = 0;               // first payload byte in the file
  std::optional<std::uint64_t> length;    // payload bytes (compressed size), if the header says
  double ascii_scale = 1.0;               // ASCII values are multiplied by this (legacy colour scalars: 255)
};

// Streams samples into a volume's voxels, in order, from chunks of any size.
class SampleDecoder {
 public:
  SampleDecoder(Volume& volume, SampleType type, int components, int component, bool big_endian);
  // Decodes the samples of `file_dims` voxels but stores only those in `region` (file axes), into
  // a volume of the region's dims.
  SampleDecoder(Volume& volume, SampleType type, int components, int component, bool big_endian,
                glm::ivec3 file_dims, const VoxelRegion& region);
  // The next sample fed is sample `sample` of the file (samples before it are skipped unread).
  void start_at(std::uint64_t sample) { samples_ = sample; }
  void feed(std::span<const std::byte> bytes);
  // One sample given as a number (ASCII payloads), converted as a binary sample of the type would be.
  void feed_value(double value);
  std::uint64_t samples_decoded() const { return samples_; }
  std::uint64_t samples_expected() const { return expected_; }

 private:
  void decode_one(const std::byte* sample);
  void store(double value);
  Volume& volume_;
  SampleType type_;
  std::size_t size_;
  std::uint64_t components_, component_;
  bool swap_;
  std::uint64_t samples_ = 0, expected_ = 0;
  std::optional<VoxelRegion> region_;
  glm::ivec3 file_dims_{0};
  std::byte partial_[8] = {};
  std::size_t partial_size_ = 0;
};

// Numbers separated by white space (or commas, which NRRD allows) into `decoder`, each times
// `scale`; fails on a token that is not a number or fewer values than the decoder expects.
Result<void> decode_ascii(std::string_view text, double scale, SampleDecoder& decoder, const std::string& name);

// Zlib's deflate expands at most 1032:1, so a stream of n bytes cannot hold more than this.
std::uint64_t max_inflated_bytes(std::uint64_t compressed_bytes);

// Inflates the zlib or gzip stream at [offset, offset + length) (several gzip members are
// concatenated), handing each decompressed chunk to `sink` (nullptr: only count), stopping once
// `expected` bytes came out. Fails on corrupt data or a stream that ends short of `expected`.
Result<void> inflate_exactly(const util::InputFile& file, std::uint64_t offset, std::uint64_t length,
                             std::uint64_t expected,
                             const std::function<void(std::span<const std::byte>)>& sink);

// Checks the layout against the file, allocates the volume with the given (positive) spacing and
// origin, and decodes the payload. Trailing bytes after the samples are ignored.
Result<Volume> read_payload(const util::InputFile& file, const PayloadLayout& layout, glm::dvec3 spacing,
                            glm::dvec3 origin);

// Samples in memory (the whole payload), for the raw decoder and its fuzzer.
Result<Volume> decode_payload_bytes(std::span<const std::byte> bytes, const PayloadLayout& layout,
                                    glm::dvec3 spacing, glm::dvec3 origin, const std::string& name);

}  // namespace vkvol::io
