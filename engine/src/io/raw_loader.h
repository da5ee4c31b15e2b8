// Headerless raw bricks. The decoder works on bytes in memory so it can be fuzzed without files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "vkvol/result.h"
#include "vkvol/volume.h"
#include "vkvol/volume_io.h"

namespace vkvol::io {

// Validates `layout` (dims > 0, a known type, sizes that fit in 64 bits) and returns the exact
// file size it implies: header_bytes + voxels * type size. `name` is the file, for messages.
Result<std::uint64_t> raw_file_bytes(const RawLayout& layout, const std::string& name);

// Decodes `bytes` (the whole file, header included) into a volume. uint8/uint16/int16 keep
// their type, everything else becomes Float32; negative spacing flips the data.
Result<Volume> parse_raw_volume(std::span<const std::byte> bytes, const RawLayout& layout,
                                const std::string& name);

// Reads `path` and decodes it; the size is checked before the file is read.
Result<Volume> load_raw_volume(const std::string& path, const RawLayout& layout, const LoadOptions& options = {});

}  // namespace vkvol::io
