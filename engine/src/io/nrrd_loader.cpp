#include "io/nrrd_loader.h"

#include <filesystem>

#include "io/loader_common.h"
#include "io/nrrd_header.h"
#include "io/payload.h"
#include "util/file_input.h"
#include "util/text.h"

namespace vkvol::io {
namespace {

// The NRRD format puts the header in the first bytes; no header in the wild comes near this.
constexpr std::uint64_t kMaxHeaderBytes = 4u << 20;

// Offset after `lines` newline characters from `offset` (NRRD 'line skip').
Result<std::uint64_t> skip_lines(const util::InputFile& file, std::uint64_t offset, std::uint64_t lines) {
  std::vector<std::byte> chunk(64 << 10);
  while (lines > 0) {
    VKVOL_ASSIGN(const std::size_t n, file.read_some(offset, chunk));
    if (n == 0)
      return make_error(ErrorCode::Parse, util::printable(file.path()) + ": the file ends inside the lines 'line skip' skips");
    for (std::size_t i = 0; i < n && lines > 0; ++i, ++offset)
      if (chunk[i] == std::byte{'\n'}) --lines;
  }
  return offset;
}

}  // namespace

Result<Volume> load_nrrd_volume(const std::string& path, const LoadOptions& options) {
  const int component = options.component;
  VKVOL_ASSIGN(const util::InputFile header_file, util::InputFile::open(path, "volume"));
  VKVOL_ASSIGN(const std::string text, header_file.read_text(0, kMaxHeaderBytes));
  VKVOL_ASSIGN(const NrrdHeader h, parse_nrrd_header(text, path));
  VKVOL_ASSIGN(const int chosen, choose_component(h.components, component, path));

  std::optional<util::InputFile> detached;
  if (h.data_file != path) {
    VKVOL_ASSIGN(detached, util::InputFile::open(h.data_file, "NRRD data file"));
  }
  const util::InputFile& data = detached ? *detached : header_file;

  PayloadLayout layout;
  layout.dims = h.dims;
  layout.type = h.type;
  layout.components = h.components;
  layout.component = chosen;
  layout.big_endian = h.big_endian;
  layout.encoding = h.encoding == "raw" ? PayloadEncoding::Raw
                    : h.encoding == "ascii" ? PayloadEncoding::Ascii
                                            : PayloadEncoding::Deflate;
  VKVOL_ASSIGN(layout.offset, skip_lines(data, h.data_offset, h.line_skip));
  if (h.byte_skip == -1) {
    // The raw samples are the last bytes of the file.
    const std::uint64_t bytes = std::uint64_t(h.dims.x) * std::uint64_t(h.dims.y) * std::uint64_t(h.dims.z) *
                                std::uint64_t(h.components) * sample_size(h.type);
    if (bytes > data.size() - std::min(data.size(), layout.offset))
      return make_error(ErrorCode::Parse, util::printable(path) + ": truncated data, expected " +
                                              std::to_string(bytes) + " bytes at the end of " +
                                              util::printable(data.path()));
    layout.offset = data.size() - bytes;
  } else {
    layout.offset += std::uint64_t(h.byte_skip);
  }

  VKVOL_ASSIGN(const PlacedGeometry whole, place_axis_aligned(h.geometry, path));
  VKVOL_ASSIGN(const RegionRead part, region_read(whole, options, path));
  const PlacedGeometry& placed = part.placed;
  layout.region = part.file;
  VKVOL_ASSIGN(Volume volume, read_payload(data, layout, placed.spacing, placed.origin));
  std::vector<std::string> notes;
  if (h.components > 1) notes.push_back("component " + std::to_string(chosen) + " of " + std::to_string(h.components));
  VKVOL_TRY(finish_volume(volume, placed, std::filesystem::path(path).filename().string() + " (NRRD)", std::move(notes)));
  return volume;
}

}  // namespace vkvol::io
