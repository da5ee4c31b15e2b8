#include "io/vti_loader.h"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include "io/loader_common.h"
#include "io/payload.h"
#include "util/file_input.h"
#include "util/text.h"
#include "util/xml.h"

namespace vkvol::io {
namespace {

using Element = util::XmlElement;

// The XML before the appended data is the header; beyond this it is no image header.
constexpr std::uint64_t kMaxXmlBytes = 256u << 20;

// ---- Values --------------------------------------------------------------------------------------

template <class T>
Result<std::vector<T>> numbers(const std::string* text, std::size_t count, const std::string& what, const std::string& path) {
  std::vector<T> out;
  if (!text) return make_error(ErrorCode::Parse, util::printable(path) + ": " + what + " is missing");
  const char* p = text->data();
  const char* end = p + text->size();
  while (p < end) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p == end) break;
    T v{};
    const auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc()) return make_error(ErrorCode::Parse, util::printable(path) + ": " + what + " is not numeric");
    out.push_back(v);
    p = next;
  }
  if (out.size() != count)
    return make_error(ErrorCode::Parse, util::printable(path) + ": " + what + " needs " + std::to_string(count) + " values");
  return out;
}

std::optional<SampleType> sample_type(const std::string& name) {
  static const std::pair<const char*, SampleType> kTypes[] = {
      {"Int8", SampleType::Int8},     {"UInt8", SampleType::UInt8},     {"Int16", SampleType::Int16},
      {"UInt16", SampleType::UInt16}, {"Int32", SampleType::Int32},     {"UInt32", SampleType::UInt32},
      {"Int64", SampleType::Int64},   {"UInt64", SampleType::UInt64},   {"Float32", SampleType::Float32},
      {"Float64", SampleType::Float64}, {"Char", SampleType::Int8},     {"UChar", SampleType::UInt8}};
  for (const auto& [n, t] : kTypes)
    if (name == n) return t;
  return std::nullopt;
}

// Base64 text (white space ignored) to bytes.
Result<std::vector<std::byte>> decode_base64(std::string_view text, const std::string& path) {
  std::vector<std::byte> out;
  out.reserve(text.size() / 4 * 3);
  std::uint32_t group = 0;
  int bits = 0;
  for (char c : text) {
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else if (c == '=' ) { group = 0, bits = 0; continue; }  // padding ends a stream; another may follow
    else if (std::isspace(static_cast<unsigned char>(c))) continue;
    else return make_error(ErrorCode::Parse, util::printable(path) + ": binary data is not base64");
    group = group << 6 | std::uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(std::byte((group >> bits) & 0xFF));
    }
  }
  return out;
}

// A binary block as VTK stores it: a byte-count header, or for compressed data a block table
// ([blocks, block size, last block size, compressed sizes...]), in the header's integer width.
class BlockReader {
 public:
  BlockReader(std::span<const std::byte> bytes, int header_bytes, bool swap)
      : bytes_(bytes), header_bytes_(std::size_t(header_bytes)), swap_(swap) {}
  std::optional<std::uint64_t> integer(std::size_t index) const {
    const std::size_t at = index * header_bytes_;
    if (at + header_bytes_ > bytes_.size()) return std::nullopt;
    std::byte b[8] = {};
    std::memcpy(b, bytes_.data() + at, header_bytes_);
    if (swap_) std::reverse(b, b + header_bytes_);
    std::uint64_t v = 0;
    if (header_bytes_ == 4) {
      std::uint32_t v32;
      std::memcpy(&v32, b, 4);
      v = v32;
    } else {
      std::memcpy(&v, b, 8);
    }
    return v;
  }

 private:
  std::span<const std::byte> bytes_;
  std::size_t header_bytes_;
  bool swap_;
};

struct ArrayLayout {
  SampleType type;
  int components = 1;
  int component = 0;
  bool big_endian = false;
  std::uint64_t bytes = 0;  // of the whole array
};

// Uncompressed: a byte count, then the samples.
Result<void> decode_plain(std::span<const std::byte> data, int header_bytes, bool swap, const ArrayLayout& a,
                          SampleDecoder& decoder, const std::string& path) {
  const auto count = BlockReader(data, header_bytes, swap).integer(0);
  if (!count) return make_error(ErrorCode::Parse, util::printable(path) + ": truncated data array header");
  if (*count < a.bytes || data.size() - std::size_t(header_bytes) < a.bytes)
    return make_error(ErrorCode::Parse, util::printable(path) + ": truncated data, an array holds " +
                                            std::to_string(std::min<std::uint64_t>(*count, data.size() - std::size_t(header_bytes))) +
                                            " of the " + std::to_string(a.bytes) + " bytes its extent needs");
  decoder.feed(data.subspan(std::size_t(header_bytes), std::size_t(a.bytes)));
  return {};
}

// zlib blocks: the table, then the blocks one after another. Every size is checked against what
// the file holds before a block is inflated.
Result<void> decode_compressed(std::span<const std::byte> header, std::span<const std::byte> blocks, int header_bytes,
                               bool swap, const ArrayLayout& a, SampleDecoder& decoder, const std::string& path) {
  const auto fail = [&](const std::string& what) { return make_error(ErrorCode::Parse, util::printable(path) + ": " + what); };
  const BlockReader table(header, header_bytes, swap);
  const auto count = table.integer(0), block_size = table.integer(1), last_size = table.integer(2);
  if (!count || !block_size || !last_size) return fail("truncated compression header");
  if (*count > header.size() / std::size_t(header_bytes)) return fail("the compression header declares more blocks than the file holds");
  const std::uint64_t last = *last_size == 0 ? *block_size : *last_size;
  const std::uint64_t total = *count == 0 ? 0 : (*count - 1) * *block_size + last;
  if (*block_size > (64u << 20) || last > *block_size) return fail("implausible compression block sizes");
  if (total != a.bytes)
    return fail("the compressed array holds " + std::to_string(total) + " bytes, its extent needs " + std::to_string(a.bytes));
  std::vector<Bytef> out(static_cast<std::size_t>(*block_size));
  std::uint64_t at = 0;
  for (std::uint64_t b = 0; b < *count; ++b) {
    const auto compressed = table.integer(std::size_t(3 + b));
    if (!compressed) return fail("truncated compression header");
    if (*compressed > blocks.size() - std::min<std::uint64_t>(at, blocks.size())) return fail("truncated compressed data");
    uLongf size = uLongf(b + 1 == *count ? last : *block_size);
    const uLongf want = size;
    if (uncompress(out.data(), &size, reinterpret_cast<const Bytef*>(blocks.data() + at), uLong(*compressed)) != Z_OK ||
        size != want)
      return fail("corrupt compressed data (zlib block " + std::to_string(b) + ")");
    decoder.feed(std::span(reinterpret_cast<const std::byte*>(out.data()), size));
    at += *compressed;
  }
  return {};
}

}  // namespace

Result<Volume> load_vti(const std::string& path, const LoadOptions& options) {
  const auto fail = [&](const std::string& what) { return make_error(ErrorCode::Parse, util::printable(path) + ": " + what); };
  VKVOL_ASSIGN(const util::InputFile file, util::InputFile::open(path, "volume"));
  // The XML reaches the appended section's marker; the binary after it is read from the file.
  VKVOL_ASSIGN(const std::string head, file.read_text(0, kMaxXmlBytes));
  // <AppendedData> holds raw bytes after a '_', not XML: the reading stops at its start tag.
  std::optional<std::uint64_t> appended_tag_end;
  VKVOL_ASSIGN(const Element root,
               util::parse_xml(head, path, {.kind = "VTK XML", .stop_at = "AppendedData"}, &appended_tag_end));
  std::optional<std::uint64_t> appended_at;
  std::string appended_encoding;
  if (appended_tag_end) {
    const std::size_t underscore = head.find('_', std::size_t(*appended_tag_end));
    if (underscore == std::string::npos) return fail("appended data without its '_' marker");
    appended_at = underscore + 1;
    const Element* appended = root.child("AppendedData");
    const std::string* encoding = appended ? appended->attribute("encoding") : nullptr;
    appended_encoding = encoding ? *encoding : "raw";
  }

  if (root.name != "VTKFile") return fail("not a VTK XML file");
  if (const std::string* type = root.attribute("type"); !type || *type != "ImageData")
    return make_error(ErrorCode::Unsupported, util::printable(path) + ": only VTK image data (type=\"ImageData\") is supported");
  const std::string* order = root.attribute("byte_order");
  const bool big_endian = order && *order == "BigEndian";
  const bool swap = big_endian != (std::endian::native == std::endian::big);
  const std::string* header_type = root.attribute("header_type");
  const int header_bytes = header_type && *header_type == "UInt64" ? 8 : 4;
  const std::string* compressor = root.attribute("compressor");
  if (compressor && *compressor != "vtkZLibDataCompressor")
    return make_error(ErrorCode::Unsupported, util::printable(path) + ": compressor " + util::printable(*compressor) +
                                                  " is not supported (zlib is); rewrite the file with zlib or none");
  const bool compressor_named = compressor != nullptr;

  const Element* image = root.child("ImageData");
  if (!image) return fail("no ImageData element");
  VKVOL_ASSIGN(const auto whole, numbers<long long>(image->attribute("WholeExtent"), 6, "WholeExtent", path));
  const Element* piece = nullptr;
  for (const Element& c : image->children)
    if (c.name == "Piece") {
      if (piece) return make_error(ErrorCode::Unsupported, util::printable(path) + ": image data in several pieces is not supported");
      piece = &c;
    }
  if (!piece) return fail("no Piece element");
  if (const std::string* extent = piece->attribute("Extent")) {
    VKVOL_ASSIGN(const auto e, numbers<long long>(extent, 6, "Extent", path));
    if (e != whole) return make_error(ErrorCode::Unsupported, util::printable(path) + ": a piece smaller than the whole extent is not supported");
  }
  glm::ivec3 dims;
  for (int a = 0; a < 3; ++a) {
    const long long n = whole[std::size_t(2 * a + 1)] - whole[std::size_t(2 * a)] + 1;
    if (n < 1 || n > (1 << 30)) return fail("empty extent (dims must be at least 1)");
    dims[a] = int(n);
  }

  // The point scalars: the array PointData names, else its first.
  const Element* point_data = piece->child("PointData");
  if (!point_data || point_data->children.empty()) return fail("no point scalars");
  const std::string* scalars = point_data->attribute("Scalars");
  const Element* array = nullptr;
  for (const Element& c : point_data->children) {
    const std::string* name = c.attribute("Name");
    if (c.name == "DataArray" && (!scalars || (name && *name == *scalars))) {
      array = &c;
      break;
    }
  }
  if (!array) return fail("no point scalars");
  const std::string* type_name = array->attribute("type");
  const std::optional<SampleType> type = type_name ? sample_type(*type_name) : std::nullopt;
  if (!type)
    return make_error(ErrorCode::Unsupported, util::printable(path) + ": data array type " +
                                                  util::printable(type_name ? *type_name : std::string("(none)")) + " is not supported");
  int components = 1;
  if (const std::string* n = array->attribute("NumberOfComponents")) {
    VKVOL_ASSIGN(const auto c, numbers<int>(n, 1, "NumberOfComponents", path));
    if (c[0] < 1 || c[0] > (1 << 16)) return fail("NumberOfComponents must be 1 to 65536");
    components = c[0];
  }
  VKVOL_ASSIGN(const int chosen, choose_component(components, options.component, path));

  SourceGeometry geometry;
  geometry.dims = dims;
  if (image->attribute("Spacing")) {
    VKVOL_ASSIGN(const auto s, numbers<double>(image->attribute("Spacing"), 3, "Spacing", path));
    geometry.spacing = {s[0], s[1], s[2]};
  }
  glm::dvec3 origin(0.0);
  if (image->attribute("Origin")) {
    VKVOL_ASSIGN(const auto o, numbers<double>(image->attribute("Origin"), 3, "Origin", path));
    origin = {o[0], o[1], o[2]};
  }
  if (image->attribute("Direction")) {
    VKVOL_ASSIGN(const auto d, numbers<double>(image->attribute("Direction"), 9, "Direction", path));
    std::copy(d.begin(), d.end(), geometry.direction.begin());
  }
  // The first sample's world position, for an extent that does not start at 0.
  const glm::dvec3 first_index{double(whole[0]), double(whole[2]), double(whole[4])};
  for (int r = 0; r < 3; ++r) {
    double p = origin[r];
    for (int c = 0; c < 3; ++c) p += geometry.direction[std::size_t(r * 3 + c)] * geometry.spacing[c] * first_index[c];
    geometry.origin[r] = p;
  }
  VKVOL_ASSIGN(const PlacedGeometry whole_placed, place_axis_aligned(geometry, path));
  // A part (LoadOptions::region): every encoding decodes as it streams and keeps only the part;
  // raw appended data reads only the part's slab of the file.
  VKVOL_ASSIGN(const RegionRead part, region_read(whole_placed, options, path));
  const PlacedGeometry& placed = part.placed;
  const glm::ivec3 kept = part.file ? part.file->end - part.file->first : dims;

  const std::uint64_t voxels = std::uint64_t(dims.x) * std::uint64_t(dims.y) * std::uint64_t(dims.z);
  if (voxels > kMaxVoxels) return make_error(ErrorCode::DeviceLimit, util::printable(path) + ": the volume exceeds the host limit");
  const ArrayLayout layout{*type, components, chosen, big_endian, voxels * std::uint64_t(components) * sample_size(*type)};
  const std::string* format = array->attribute("format");
  const std::string form = format ? *format : "ascii";
  const bool compressed = compressor_named && form != "ascii";  // compression applies to binary data only

  // What the array's encoding can hold is checked before the volume is allocated.
  std::vector<std::byte> bytes;            // inline or base64 data, decoded
  std::vector<std::byte> table_storage;    // a base64 compression table, decoded
  std::string encoded_storage;             // appended base64 text
  std::span<const std::byte> header, blocks;
  std::optional<std::uint64_t> raw_offset;  // appended raw uncompressed: streamed from the file
  if (form == "ascii") {
    if (voxels * std::uint64_t(components) > array->text.size() / 2 + 1)
      return fail("truncated data, the ASCII array cannot hold its extent's " + std::to_string(voxels * std::uint64_t(components)) + " values");
  } else if (form == "binary" || form == "appended") {
    std::string_view encoded;
    if (form == "binary") {
      encoded = array->text;
    } else {
      if (!appended_at) return fail("an appended array but no AppendedData");
      const std::string* offset_text = array->attribute("offset");
      VKVOL_ASSIGN(const auto offset, numbers<std::uint64_t>(offset_text, 1, "offset", path));
      const std::uint64_t start = *appended_at + offset[0];
      if (start > file.size()) return fail("truncated appended data");
      if (appended_encoding == "raw" && !compressed) {
        raw_offset = start;
      } else if (appended_encoding == "raw") {
        // The table's first three entries give its length, then the blocks follow it.
        std::byte first[24];
        VKVOL_TRY(file.read_exact(start, std::span(first, std::size_t(3 * header_bytes))));
        const auto count = BlockReader(std::span(first, std::size_t(3 * header_bytes)), header_bytes, swap).integer(0);
        const std::uint64_t table = (3 + *count) * std::uint64_t(header_bytes);
        if (*count > file.size() || start + table > file.size()) return fail("truncated compression header");
        VKVOL_ASSIGN(std::string raw, file.read_text(start, file.size() - start));
        bytes.assign(reinterpret_cast<const std::byte*>(raw.data()), reinterpret_cast<const std::byte*>(raw.data()) + raw.size());
        header = std::span(bytes).first(std::size_t(table));
        blocks = std::span(bytes).subspan(std::size_t(table));
      } else if (appended_encoding == "base64") {
        VKVOL_ASSIGN(std::string text, file.read_text(start, file.size() - start));
        // The array's base64 ends where the appended section's next array or closing tag starts.
        const std::size_t end = text.find_first_of("<_", 0);
        encoded_storage = text.substr(0, end);
        encoded = encoded_storage;
      } else {
        return make_error(ErrorCode::Unsupported, util::printable(path) + ": appended data encoding " +
                                                      util::printable(appended_encoding) + " is not supported");
      }
    }
    if (!raw_offset && header.empty()) {
      if (!compressed) {
        VKVOL_ASSIGN(bytes, decode_base64(encoded, path));
      } else {
        // The table is base64 on its own; its first 3 entries are the first 4·width characters.
        const std::size_t lead = std::size_t(4 * header_bytes);
        std::string_view trimmed = encoded;
        while (!trimmed.empty() && std::isspace(static_cast<unsigned char>(trimmed.front()))) trimmed.remove_prefix(1);
        VKVOL_ASSIGN(const auto first, decode_base64(trimmed.substr(0, lead), path));
        const auto count = BlockReader(first, header_bytes, swap).integer(0);
        if (!count || *count > trimmed.size()) return fail("truncated compression header");
        const std::size_t table_chars = std::size_t(((3 + *count) * std::uint64_t(header_bytes) + 2) / 3 * 4);
        if (table_chars > trimmed.size()) return fail("truncated compression header");
        VKVOL_ASSIGN(table_storage, decode_base64(trimmed.substr(0, table_chars), path));
        VKVOL_ASSIGN(bytes, decode_base64(trimmed.substr(table_chars), path));
        header = table_storage;
        blocks = bytes;
      }
    }
  } else {
    return fail("unknown data array format " + util::printable(form));
  }

  Result<Volume> read = make_error(ErrorCode::Internal, "unread");
  if (raw_offset) {
    // Appended raw and uncompressed: a byte count, then the samples, read in chunks.
    std::byte count_bytes[8];
    VKVOL_TRY(file.read_exact(*raw_offset, std::span(count_bytes, std::size_t(header_bytes))));
    const auto count = BlockReader(std::span(count_bytes, std::size_t(header_bytes)), header_bytes, swap).integer(0);
    if (*count < layout.bytes || file.size() - *raw_offset - std::uint64_t(header_bytes) < layout.bytes)
      return fail("truncated data, an array holds fewer than the " + std::to_string(layout.bytes) + " bytes its extent needs");
    PayloadLayout p;
    p.dims = dims;
    p.type = layout.type;
    p.components = components;
    p.component = chosen;
    p.big_endian = big_endian;
    p.offset = *raw_offset + std::uint64_t(header_bytes);
    p.region = part.file;
    read = read_payload(file, p, placed.spacing, placed.origin);
  } else {
    if (compressed && layout.bytes > max_inflated_bytes(blocks.size()))
      return fail("declares " + std::to_string(layout.bytes) + " bytes of data but holds only " +
                  std::to_string(blocks.size()) + " compressed bytes (deflate cannot expand more than 1032:1)");
    VKVOL_ASSIGN(Volume volume, Volume::create(kept, storage_type(layout.type), placed.spacing, placed.origin));
    SampleDecoder decoder = part.file ? SampleDecoder(volume, layout.type, components, chosen, big_endian, dims, *part.file)
                                      : SampleDecoder(volume, layout.type, components, chosen, big_endian);
    if (form == "ascii") {
      VKVOL_TRY(decode_ascii(array->text, 1.0, decoder, path));
    } else if (compressed) {
      VKVOL_TRY(decode_compressed(header, blocks, header_bytes, swap, layout, decoder, path));
    } else {
      VKVOL_TRY(decode_plain(bytes, header_bytes, swap, layout, decoder, path));
    }
    volume.update_range();
    read = std::move(volume);
  }
  VKVOL_ASSIGN(Volume volume, std::move(read));
  std::vector<std::string> notes;
  if (components > 1) notes.push_back("component " + std::to_string(chosen) + " of " + std::to_string(components));
  VKVOL_TRY(finish_volume(volume, placed, std::filesystem::path(path).filename().string() + " (VTK image data)", std::move(notes)));
  return volume;
}

}  // namespace vkvol::io
