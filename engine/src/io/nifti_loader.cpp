#include "io/nifti_loader.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <vector>

#include "io/loader_common.h"
#include "io/payload.h"
#include "util/file_input.h"
#include "util/text.h"

namespace vkvol::io {
namespace {

constexpr std::size_t kHeader1 = 348, kHeader2 = 540;

// The header's fields vkvol uses, in the widths of NIfTI-2.
struct NiftiHeader {
  int version = 1;
  bool swap = false;  // the file's byte order differs from this machine's
  std::int64_t dim[8] = {};
  int datatype = 0;
  double pixdim[8] = {};
  std::int64_t vox_offset = 0;
  double scl_slope = 0.0, scl_inter = 0.0;
  int qform_code = 0, sform_code = 0;
  double quatern[3] = {}, qoffset[3] = {};  // b, c, d; x, y, z
  double srow[3][4] = {};
};

template <class T>
T field(const std::byte* header, std::size_t offset, bool swap) {
  std::byte b[sizeof(T)];
  std::memcpy(b, header + offset, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

Error parse_error(const std::string& path, const std::string& what) {
  return make_error(ErrorCode::Parse, util::printable(path) + ": " + what);
}

// The header's first bytes, decompressed if the file is gzip.
Result<std::vector<std::byte>> read_header(const util::InputFile& file, bool gzip) {
  std::vector<std::byte> bytes;
  const std::uint64_t want = std::min<std::uint64_t>(kHeader2, gzip ? kHeader2 : file.size());
  if (!gzip) {
    bytes.resize(std::size_t(want));
    VKVOL_ASSIGN(const std::size_t n, file.read_some(0, bytes));
    bytes.resize(n);
    return bytes;
  }
  // A stream shorter than 540 bytes may still hold a NIfTI-1 header: take what there is.
  auto sink = [&](std::span<const std::byte> chunk) { bytes.insert(bytes.end(), chunk.begin(), chunk.end()); };
  auto inflated = inflate_exactly(file, 0, file.size(), want, sink);
  if (!inflated.ok() && bytes.size() < kHeader1) return inflated.error();
  return bytes;
}

Result<NiftiHeader> parse_header(std::span<const std::byte> h, const std::string& path) {
  NiftiHeader n;
  if (h.size() < kHeader1) return parse_error(path, "too short for a NIfTI header");
  const std::int32_t size = field<std::int32_t>(h.data(), 0, false);
  const std::int32_t swapped = field<std::int32_t>(h.data(), 0, true);
  if (size == kHeader1 || swapped == kHeader1) {
    n.version = 1;
    n.swap = size != kHeader1;
  } else if (size == kHeader2 || swapped == kHeader2) {
    n.version = 2;
    n.swap = size != kHeader2;
    if (h.size() < kHeader2) return parse_error(path, "too short for a NIfTI-2 header");
  } else {
    return parse_error(path, "not a NIfTI file (sizeof_hdr is neither 348 nor 540)");
  }
  const std::byte* p = h.data();
  if (n.version == 1) {
    const char* magic = reinterpret_cast<const char*>(p + 344);
    if (std::memcmp(magic, "n+1\0", 4) != 0)
      return std::memcmp(magic, "ni1\0", 4) == 0
                 ? make_error(ErrorCode::Unsupported, util::printable(path) + ": a NIfTI header with its data in a "
                                                                              "separate .img file is not supported")
                 : parse_error(path, "not a NIfTI-1 file (no n+1 magic)");
    for (int i = 0; i < 8; ++i) n.dim[i] = field<std::int16_t>(p, 40 + 2 * std::size_t(i), n.swap);
    n.datatype = field<std::int16_t>(p, 70, n.swap);
    for (int i = 0; i < 8; ++i) n.pixdim[i] = field<float>(p, 76 + 4 * std::size_t(i), n.swap);
    const double offset = field<float>(p, 108, n.swap);
    if (!std::isfinite(offset) || offset < 0.0 || offset > 1e12) return parse_error(path, "vox_offset is invalid");
    n.vox_offset = std::int64_t(offset);
    n.scl_slope = field<float>(p, 112, n.swap);
    n.scl_inter = field<float>(p, 116, n.swap);
    n.qform_code = field<std::int16_t>(p, 252, n.swap);
    n.sform_code = field<std::int16_t>(p, 254, n.swap);
    for (int i = 0; i < 3; ++i) {
      n.quatern[i] = field<float>(p, 256 + 4 * std::size_t(i), n.swap);
      n.qoffset[i] = field<float>(p, 268 + 4 * std::size_t(i), n.swap);
      for (int c = 0; c < 4; ++c) n.srow[i][c] = field<float>(p, 280 + 16 * std::size_t(i) + 4 * std::size_t(c), n.swap);
    }
  } else {
    if (std::memcmp(p + 4, "n+2\0", 4) != 0) return parse_error(path, "not a NIfTI-2 file (no n+2 magic)");
    n.datatype = field<std::int16_t>(p, 12, n.swap);
    for (int i = 0; i < 8; ++i) n.dim[i] = field<std::int64_t>(p, 16 + 8 * std::size_t(i), n.swap);
    for (int i = 0; i < 8; ++i) n.pixdim[i] = field<double>(p, 104 + 8 * std::size_t(i), n.swap);
    n.vox_offset = field<std::int64_t>(p, 168, n.swap);
    n.scl_slope = field<double>(p, 176, n.swap);
    n.scl_inter = field<double>(p, 184, n.swap);
    n.qform_code = field<std::int32_t>(p, 344, n.swap);
    n.sform_code = field<std::int32_t>(p, 348, n.swap);
    for (int i = 0; i < 3; ++i) {
      n.quatern[i] = field<double>(p, 352 + 8 * std::size_t(i), n.swap);
      n.qoffset[i] = field<double>(p, 376 + 8 * std::size_t(i), n.swap);
      for (int c = 0; c < 4; ++c) n.srow[i][c] = field<double>(p, 400 + 32 * std::size_t(i) + 8 * std::size_t(c), n.swap);
    }
  }
  if (n.dim[0] < 1 || n.dim[0] > 7) return parse_error(path, "dim[0] must be in [1, 7], got " + std::to_string(n.dim[0]));
  for (int i = 1; i <= n.dim[0]; ++i)
    if (n.dim[i] < 1 || n.dim[i] > (1 << 30))
      return parse_error(path, "dim[" + std::to_string(i) + "] must be in [1, 2^30], got " + std::to_string(n.dim[i]));
  if (n.vox_offset < std::int64_t(n.version == 1 ? kHeader1 : kHeader2))
    return parse_error(path, "vox_offset " + std::to_string(n.vox_offset) + " lies inside the header");
  return n;
}

// Where the grid lies in the scanner's RAS+ space: the sform when its code is set, else the qform
// (quaternion, offset, pixdim and qfac), else pixdim alone with no anatomical frame (NIfTI's
// "method 1"). A matrix that is not finite or has a zero column is ignored, with a note.
SourceGeometry nifti_geometry(const NiftiHeader& h, glm::ivec3 dims, std::vector<std::string>& notes) {
  SourceGeometry g;
  g.dims = dims;
  for (int a = 0; a < 3; ++a) {
    const double s = std::fabs(h.pixdim[a + 1]);
    g.spacing[a] = std::isfinite(s) && s > 0.0 ? s : 1.0;  // a missing pixdim means unit spacing
  }
  auto usable = [](const SourceGeometry& m) {
    for (double e : m.direction)
      if (!std::isfinite(e)) return false;
    for (int c = 0; c < 3; ++c)
      if (!(glm::length(glm::dvec3(m.direction[c], m.direction[3 + c], m.direction[6 + c])) > 0.0)) return false;
    return std::isfinite(m.origin.x) && std::isfinite(m.origin.y) && std::isfinite(m.origin.z);
  };
  if (h.sform_code > 0) {
    SourceGeometry m = g;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m.direction[std::size_t(r * 3 + c)] = h.srow[r][c];
      m.origin[r] = h.srow[r][3];
    }
    // The columns carry the spacing: split it out so the direction is unit length.
    for (int c = 0; c < 3; ++c) {
      const double length = glm::length(glm::dvec3(m.direction[std::size_t(c)], m.direction[std::size_t(3 + c)],
                                                   m.direction[std::size_t(6 + c)]));
      m.spacing[c] = length;
      for (int r = 0; r < 3 && length > 0.0; ++r) m.direction[std::size_t(r * 3 + c)] /= length;
    }
    if (usable(m)) {
      m.anatomy = AnatomicalFrame::ras();
      return m;
    }
    notes.push_back("sform ignored (not finite or degenerate)");
  }
  if (h.qform_code > 0) {
    SourceGeometry m = g;
    const double b = h.quatern[0], c = h.quatern[1], d = h.quatern[2];
    const double a = std::sqrt(std::max(0.0, 1.0 - (b * b + c * c + d * d)));
    const double rotation[9] = {a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c),
                                2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b),
                                2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b};
    const double qfac = h.pixdim[0] < 0.0 ? -1.0 : 1.0;  // −1: the slice axis runs against the rotation
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) m.direction[std::size_t(r * 3 + k)] = rotation[r * 3 + k] * (k == 2 ? qfac : 1.0);
    for (int r = 0; r < 3; ++r) m.origin[r] = h.qoffset[r];
    if (usable(m)) {
      m.anatomy = AnatomicalFrame::ras();
      return m;
    }
    notes.push_back("qform ignored (not finite)");
  }
  return g;
}

Result<SampleType> sample_type(int datatype, const std::string& path) {
  switch (datatype) {
    case 2: return SampleType::UInt8;
    case 4: return SampleType::Int16;
    case 8: return SampleType::Int32;
    case 16: return SampleType::Float32;
    case 64: return SampleType::Float64;
    case 256: return SampleType::Int8;
    case 512: return SampleType::UInt16;
    case 768: return SampleType::UInt32;
    case 1024: return SampleType::Int64;
    case 1280: return SampleType::UInt64;
    default:
      return make_error(ErrorCode::Unsupported, util::printable(path) + ": NIfTI datatype " + std::to_string(datatype) +
                                                    " (complex, RGB or 128-bit) is not supported");
  }
}

}  // namespace

Result<Volume> load_nifti_volume(const std::string& path, const LoadOptions& options) {
  VKVOL_ASSIGN(const util::InputFile file, util::InputFile::open(path, "volume"));
  std::byte magic[2] = {};
  VKVOL_ASSIGN(const std::size_t got, file.read_some(0, magic));
  const bool gzip = got == 2 && magic[0] == std::byte{0x1f} && magic[1] == std::byte{0x8b};
  VKVOL_ASSIGN(const std::vector<std::byte> header_bytes, read_header(file, gzip));
  VKVOL_ASSIGN(const NiftiHeader h, parse_header(header_bytes, path));
  VKVOL_ASSIGN(const SampleType type, sample_type(h.datatype, path));

  glm::ivec3 dims(1);
  std::int64_t volumes = 1;  // dims 4..7 multiply into separate volumes, stored one after another
  for (int i = 1; i <= h.dim[0]; ++i) {
    if (i <= 3) dims[i - 1] = int(h.dim[i]);
    else volumes *= h.dim[i];
  }
  if (volumes > (1 << 20)) return parse_error(path, "more than 2^20 volumes");
  VKVOL_ASSIGN(const int chosen, choose_component(int(volumes), options.component, path));

  std::vector<std::string> notes;
  const SourceGeometry geometry = nifti_geometry(h, dims, notes);
  VKVOL_ASSIGN(const PlacedGeometry whole, place_axis_aligned(geometry, path));
  // A part (LoadOptions::region): uncompressed files are read over the part's z slab only,
  // compressed ones decoded as they stream; either keeps only the part.
  VKVOL_ASSIGN(const RegionRead part, region_read(whole, options, path));
  const PlacedGeometry& placed = part.placed;
  const glm::ivec3 kept = part.file ? part.file->end - part.file->first : dims;

  const std::uint64_t voxel_bytes = std::uint64_t(dims.x) * std::uint64_t(dims.y) * std::uint64_t(dims.z) *
                                    sample_size(type);
  const std::uint64_t begin = std::uint64_t(h.vox_offset) + std::uint64_t(chosen) * voxel_bytes, end = begin + voxel_bytes;
  const bool scaled = std::isfinite(h.scl_slope) && std::isfinite(h.scl_inter) && h.scl_slope != 0.0 &&
                      (h.scl_slope != 1.0 || h.scl_inter != 0.0);
  // What the header declares is held against the file before the volume is allocated.
  if (!gzip && end > file.size())
    return parse_error(path, "truncated data, expected " + std::to_string(end) + " bytes, the file holds " +
                                 std::to_string(file.size()));
  if (gzip && end > max_inflated_bytes(file.size()))
    return parse_error(path, "declares " + std::to_string(end) + " bytes of data but holds only " +
                                 std::to_string(file.size()) + " compressed bytes (deflate cannot expand more than 1032:1)");
  if (gzip && end > 16 * file.size()) VKVOL_TRY(inflate_exactly(file, 0, file.size(), end, nullptr));

  // Scaled data is float whatever it was stored as.
  VKVOL_ASSIGN(Volume volume,
               Volume::create(kept, scaled ? VoxelType::Float32 : storage_type(type), placed.spacing, placed.origin));
  const bool file_big_endian = (std::endian::native == std::endian::big) != h.swap;
  SampleDecoder decoder = part.file ? SampleDecoder(volume, type, 1, 0, file_big_endian, dims, *part.file)
                                    : SampleDecoder(volume, type, 1, 0, file_big_endian);
  if (gzip) {
    // The samples sit at an offset of the decompressed stream.
    std::uint64_t position = 0;
    VKVOL_TRY(inflate_exactly(file, 0, file.size(), end, [&](std::span<const std::byte> chunk) {
      const std::uint64_t skip = position < begin ? std::min<std::uint64_t>(begin - position, chunk.size()) : 0;
      decoder.feed(chunk.subspan(std::size_t(skip)));
      position += chunk.size();
    }));
  } else {
    const std::uint64_t slice_samples = std::uint64_t(dims.x) * std::uint64_t(dims.y);
    const std::uint64_t z0 = part.file ? std::uint64_t(part.file->first.z) : 0;
    const std::uint64_t z1 = part.file ? std::uint64_t(part.file->end.z) : std::uint64_t(dims.z);
    decoder.start_at(z0 * slice_samples);
    const std::uint64_t slab_end = begin + z1 * slice_samples * sample_size(type);
    std::vector<std::byte> chunk(std::size_t(std::min<std::uint64_t>(voxel_bytes, 1u << 20)));
    for (std::uint64_t at = begin + z0 * slice_samples * sample_size(type); at < slab_end;) {
      const std::size_t n = std::size_t(std::min<std::uint64_t>(chunk.size(), slab_end - at));
      VKVOL_TRY(file.read_exact(at, std::span(chunk).first(n)));
      decoder.feed(std::span(chunk).first(n));
      at += n;
    }
  }
  if (volumes > 1) notes.push_back("volume " + std::to_string(chosen) + " of " + std::to_string(volumes));
  if (scaled) {
    float* f = reinterpret_cast<float*>(volume.data());
    for (std::size_t i = 0; i < volume.voxel_count(); ++i) f[i] = to_float(h.scl_slope * double(f[i]) + h.scl_inter);
    notes.push_back("scaled by scl_slope " + std::to_string(h.scl_slope) + ", scl_inter " + std::to_string(h.scl_inter));
  }
  volume.update_range();
  VKVOL_TRY(finish_volume(volume, placed, std::filesystem::path(path).filename().string() + " (NIfTI)", std::move(notes)));
  return volume;
}

}  // namespace vkvol::io
