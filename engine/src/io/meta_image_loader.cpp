#include "io/meta_image_loader.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include "io/loader_common.h"
#include "io/payload.h"
#include "util/file_input.h"
#include "util/text.h"

namespace vkvol::io {
namespace {

// A MetaImage header is a few hundred bytes of "Key = Value" lines ending with ElementDataFile.
constexpr std::uint64_t kMaxHeaderBytes = 1u << 20;

struct MetaType {
  const char* name;
  SampleType type;
};
// MetaIO's element types (MET_LONG is 32-bit there); the _ARRAY spellings mean the same.
const MetaType kTypes[] = {
    {"MET_CHAR", SampleType::Int8},       {"MET_UCHAR", SampleType::UInt8},
    {"MET_SHORT", SampleType::Int16},     {"MET_USHORT", SampleType::UInt16},
    {"MET_INT", SampleType::Int32},       {"MET_UINT", SampleType::UInt32},
    {"MET_LONG", SampleType::Int32},      {"MET_ULONG", SampleType::UInt32},
    {"MET_LONG_LONG", SampleType::Int64}, {"MET_ULONG_LONG", SampleType::UInt64},
    {"MET_FLOAT", SampleType::Float32},   {"MET_DOUBLE", SampleType::Float64},
};

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return std::string(s.substr(b, e - b));
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

bool is_true(const std::string& v) { return v == "True" || v == "true" || v == "TRUE" || v == "1"; }
bool is_false(const std::string& v) { return v == "False" || v == "false" || v == "FALSE" || v == "0"; }

class Header {
 public:
  Header(std::string path) : path_(std::move(path)) {}

  Error fail(const std::string& what) const { return make_error(ErrorCode::Parse, util::printable(path_) + ": " + what); }

  Result<void> add(const std::string& key, const std::string& value) {
    if (!fields_.emplace(key, value).second) return fail("key '" + util::printable(key) + "' appears twice");
    return {};
  }
  const std::string* find(const std::string& key) const {
    const auto it = fields_.find(key);
    return it == fields_.end() ? nullptr : &it->second;
  }
  Result<bool> flag(const std::string& key, bool fallback) const {
    const std::string* v = find(key);
    if (!v) return fallback;
    if (is_true(*v)) return true;
    if (is_false(*v)) return false;
    return fail("key " + key + " must be True or False, got '" + util::printable(*v) + "'");
  }
  Result<std::vector<double>> numbers(const std::string& key, std::size_t count) const {
    const std::string* v = find(key);
    std::vector<double> out;
    if (!v) return out;
    for (const std::string& w : words(*v)) {
      double x = 0.0;
      const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
      if (ec != std::errc() || end != w.data() + w.size() || !std::isfinite(x))
        return fail("key " + key + ": '" + util::printable(w) + "' is not a finite number");
      out.push_back(x);
    }
    // Files in the wild give 2D images three spacings; MetaIO reads the first NDims, so does vkvol.
    if (out.size() < count) return fail("key " + key + " needs " + std::to_string(count) + " values");
    out.resize(count);
    return out;
  }
  Result<std::int64_t> integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const {
    const std::string* v = find(key);
    if (!v) return fallback;
    std::int64_t x = 0;
    const std::string t = trim(*v);
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (ec != std::errc() || end != t.data() + t.size() || t.empty() || x < lo || x > hi)
      return fail("key " + key + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got '" + util::printable(*v) + "'");
    return x;
  }

 private:
  std::string path_;
  std::map<std::string, std::string> fields_;
};

// The world (LPS) direction of each axis from an orientation code such as "RAI"; none for a code
// that is not one ("???" from writers that do not know).
std::optional<std::array<glm::dvec3, 3>> anatomical_axes(const std::string& code) {
  std::array<glm::dvec3, 3> axes{};
  std::array<bool, 3> used{false, false, false};
  const std::string c = util::lower_ascii(code);
  bool ok = c.size() == 3;
  for (std::size_t a = 0; ok && a < 3; ++a) {
    int w = -1;
    double sign = 1.0;
    switch (c[a]) {
      case 'r': w = 0; break;  // from the right: towards the left, +x in LPS
      case 'l': w = 0, sign = -1.0; break;
      case 'a': w = 1; break;  // from anterior: towards posterior, +y
      case 'p': w = 1, sign = -1.0; break;
      case 'i': w = 2; break;  // from inferior: towards superior, +z
      case 's': w = 2, sign = -1.0; break;
      default: ok = false; continue;
    }
    ok = !used[std::size_t(w)];
    used[std::size_t(w)] = true;
    axes[a] = glm::dvec3(0.0);
    axes[a][w] = sign;
  }
  if (!ok) return std::nullopt;
  return axes;
}

}  // namespace

Result<Volume> load_meta_image(const std::string& path, const LoadOptions& options) {
  const int component = options.component;
  VKVOL_ASSIGN(const util::InputFile file, util::InputFile::open(path, "volume"));
  VKVOL_ASSIGN(const std::string text, file.read_text(0, kMaxHeaderBytes));
  Header h(path);

  // Fields up to and including ElementDataFile, which ends the header; LOCAL data starts on the
  // next line.
  std::uint64_t data_offset = 0;
  bool ended = false;
  for (std::size_t at = 0; at < text.size() && !ended;) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) break;  // a header line always ends before the data
    const std::string line = text.substr(at, nl - at);
    at = nl + 1;
    if (trim(line).empty()) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) return h.fail("header line '" + util::printable(trim(line)) + "' is not 'Key = Value'");
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    VKVOL_TRY(h.add(key, value));
    if (key == "ElementDataFile") {
      ended = true;
      data_offset = at;
    }
  }
  if (!ended) return h.fail("no ElementDataFile line ends the MetaImage header");

  if (const std::string* type = h.find("ObjectType"); type && *type != "Image")
    return make_error(ErrorCode::Unsupported, util::printable(path) + ": ObjectType " + util::printable(*type) +
                                                  " is not an image");
  VKVOL_ASSIGN(const std::int64_t ndims, h.integer("NDims", -1, 2, 3));
  if (ndims < 0) return h.fail("missing key NDims (2 or 3)");
  const std::size_t n = std::size_t(ndims);
  VKVOL_ASSIGN(const std::vector<double> dim_size, h.numbers("DimSize", n));
  if (dim_size.empty()) return h.fail("missing key DimSize");
  glm::ivec3 dims(1);
  for (std::size_t a = 0; a < n; ++a) {
    if (dim_size[a] < 1 || dim_size[a] > (1 << 30) || dim_size[a] != std::floor(dim_size[a]))
      return h.fail("key DimSize: every size must be an integer in [1, 2^30]");
    dims[int(a)] = int(dim_size[a]);
  }

  const std::string* element = h.find("ElementType");
  if (!element) return h.fail("missing key ElementType");
  std::string base = *element;
  if (base.size() > 6 && base.compare(base.size() - 6, 6, "_ARRAY") == 0) base.resize(base.size() - 6);
  const auto type = std::find_if(std::begin(kTypes), std::end(kTypes), [&](const MetaType& t) { return base == t.name; });
  if (type == std::end(kTypes))
    return make_error(ErrorCode::Unsupported, util::printable(path) + ": unsupported ElementType '" +
                                                  util::printable(*element) + "'");
  VKVOL_ASSIGN(const std::int64_t channels, h.integer("ElementNumberOfChannels", 1, 1, 1 << 16));
  VKVOL_ASSIGN(const int chosen, choose_component(int(channels), component, path));

  SourceGeometry geometry;
  geometry.dims = dims;
  VKVOL_ASSIGN(const std::vector<double> spacing, h.numbers("ElementSpacing", n));
  for (std::size_t a = 0; a < spacing.size(); ++a) geometry.spacing[int(a)] = spacing[a];
  for (const char* key : {"Offset", "Position", "Origin"}) {
    VKVOL_ASSIGN(const std::vector<double> origin, h.numbers(key, n));
    for (std::size_t a = 0; a < origin.size(); ++a) geometry.origin[int(a)] = origin[a];
  }
  // MetaImage's physical space is ITK's: LPS. An AnatomicalOrientation ("RAI": each letter the
  // side its axis comes from, so RAI is LPS itself) marks the data as a patient's; it gives the
  // axes when no matrix does.
  const std::string* code = h.find("AnatomicalOrientation");
  if (const auto axes = code ? anatomical_axes(*code) : std::nullopt) {
    geometry.anatomy = AnatomicalFrame::lps();
    for (std::size_t c = 0; c < 3; ++c)
      for (std::size_t r = 0; r < 3; ++r) geometry.direction[r * 3 + c] = (*axes)[c][int(r)];
  }
  // Row i of TransformMatrix is the direction of axis i (ITK's reading of the key).
  for (const char* key : {"TransformMatrix", "Rotation", "Orientation"}) {
    VKVOL_ASSIGN(const std::vector<double> m, h.numbers(key, n * n));
    for (std::size_t c = 0; c < n && !m.empty(); ++c)
      for (std::size_t r = 0; r < n; ++r) geometry.direction[r * 3 + c] = m[c * n + r];
  }
  VKVOL_ASSIGN(const PlacedGeometry whole, place_axis_aligned(geometry, path));
  VKVOL_ASSIGN(const RegionRead part, region_read(whole, options, path));
  const PlacedGeometry& placed = part.placed;

  PayloadLayout layout;
  layout.dims = dims;
  layout.type = type->type;
  layout.components = int(channels);
  layout.component = chosen;
  VKVOL_ASSIGN(const bool msb, h.flag("BinaryDataByteOrderMSB", false));
  VKVOL_ASSIGN(const bool element_msb, h.flag("ElementByteOrderMSB", msb));
  layout.big_endian = element_msb;
  VKVOL_ASSIGN(const bool binary, h.flag("BinaryData", true));
  VKVOL_ASSIGN(const bool compressed, h.flag("CompressedData", false));
  layout.encoding = compressed ? PayloadEncoding::Deflate : binary ? PayloadEncoding::Raw : PayloadEncoding::Ascii;
  VKVOL_ASSIGN(const std::int64_t compressed_size, h.integer("CompressedDataSize", -1, 0, INT64_MAX));
  if (compressed && compressed_size >= 0) layout.length = std::uint64_t(compressed_size);
  if (compressed && compressed_size == 0) return h.fail("CompressedDataSize is 0: the compressed data is missing");
  VKVOL_ASSIGN(const std::int64_t header_size, h.integer("HeaderSize", 0, -1, INT64_MAX));

  const std::string data_file = *h.find("ElementDataFile");
  std::optional<util::InputFile> detached;
  if (data_file == "LOCAL") {
    layout.offset = data_offset;
  } else {
    if (data_file.empty() || data_file == "LIST" || data_file.find('%') != std::string::npos ||
        words(data_file).size() != 1)
      return make_error(ErrorCode::Unsupported, util::printable(path) + ": ElementDataFile '" +
                                                    util::printable(data_file) +
                                                    "': only LOCAL or a single data file is supported");
    const std::filesystem::path df(data_file);
    const std::string resolved = df.is_absolute() ? data_file : (std::filesystem::path(path).parent_path() / df).string();
    VKVOL_ASSIGN(detached, util::InputFile::open(resolved, "MetaImage data file"));
    layout.offset = 0;
  }
  const util::InputFile& data = detached ? *detached : file;
  if (header_size == -1) {
    // The raw samples are the last bytes of the data file.
    const std::uint64_t bytes = std::uint64_t(dims.x) * std::uint64_t(dims.y) * std::uint64_t(dims.z) *
                                std::uint64_t(channels) * sample_size(layout.type);
    if (layout.encoding != PayloadEncoding::Raw || bytes > data.size() - std::min(data.size(), layout.offset))
      return h.fail("HeaderSize -1 needs uncompressed binary data of " + std::to_string(bytes) + " bytes");
    layout.offset = data.size() - bytes;
  } else {
    layout.offset += std::uint64_t(header_size);
  }

  layout.region = part.file;
  VKVOL_ASSIGN(Volume volume, read_payload(data, layout, placed.spacing, placed.origin));
  std::vector<std::string> notes;
  if (channels > 1) notes.push_back("component " + std::to_string(chosen) + " of " + std::to_string(channels));
  VKVOL_TRY(finish_volume(volume, placed, std::filesystem::path(path).filename().string() + " (MetaImage)", std::move(notes)));
  return volume;
}

}  // namespace vkvol::io
