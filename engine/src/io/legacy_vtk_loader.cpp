#include "io/legacy_vtk_loader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>

#include "io/loader_common.h"
#include "io/payload.h"
#include "util/file_input.h"
#include "util/text.h"

namespace vkvol::io {
namespace {

// The header of a structured-points file is a few lines; a FIELD block may add names.
constexpr std::uint64_t kMaxHeaderBytes = 1u << 20;

struct TypeName {
  const char* name;
  SampleType type;
};
// The legacy format's type names ("long" is 64-bit as VTK writes it on every platform it runs on).
const TypeName kTypes[] = {
    {"unsigned_char", SampleType::UInt8},   {"char", SampleType::Int8},
    {"unsigned_short", SampleType::UInt16}, {"short", SampleType::Int16},
    {"unsigned_int", SampleType::UInt32},   {"int", SampleType::Int32},
    {"unsigned_long", SampleType::UInt64},  {"long", SampleType::Int64},
    {"vtktypeuint64", SampleType::UInt64},  {"vtktypeint64", SampleType::Int64},
    {"float", SampleType::Float32},         {"double", SampleType::Float64},
};

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Reads the header line by line from a text buffer, tracking the byte offset of what follows.
class Lines {
 public:
  explicit Lines(const std::string& text) : text_(text) {}
  // The next line, without its end of line; nullopt at the end of the buffer.
  std::optional<std::string> next() {
    if (at_ >= text_.size()) return std::nullopt;
    const std::size_t nl = text_.find('\n', at_);
    const std::size_t end = nl == std::string::npos ? text_.size() : nl;
    std::string line = text_.substr(at_, end - at_);
    at_ = nl == std::string::npos ? text_.size() : nl + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
  }
  // The next line that is not blank, split into words.
  std::optional<std::vector<std::string>> words() {
    while (auto line = next()) {
      std::vector<std::string> w;
      std::size_t i = 0;
      while (i < line->size()) {
        while (i < line->size() && std::isspace(static_cast<unsigned char>((*line)[i]))) ++i;
        const std::size_t b = i;
        while (i < line->size() && !std::isspace(static_cast<unsigned char>((*line)[i]))) ++i;
        if (i > b) w.push_back(line->substr(b, i - b));
      }
      if (!w.empty()) return w;
    }
    return std::nullopt;
  }
  std::uint64_t offset() const { return at_; }

 private:
  const std::string& text_;
  std::size_t at_ = 0;
};

template <class T>
bool number(const std::string& word, T& out) {
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), out);
  return ec == std::errc() && end == word.data() + word.size();
}

}  // namespace

Result<Volume> load_legacy_vtk(const std::string& path, const LoadOptions& options) {
  const int component = options.component;
  const auto fail = [&](const std::string& what) { return make_error(ErrorCode::Parse, util::printable(path) + ": " + what); };
  VKVOL_ASSIGN(const util::InputFile file, util::InputFile::open(path, "volume"));
  VKVOL_ASSIGN(const std::string text, file.read_text(0, kMaxHeaderBytes));
  Lines lines(text);
  const auto magic = lines.next();
  if (!magic || magic->rfind("# vtk DataFile", 0) != 0) return fail("not a legacy VTK file (no '# vtk DataFile' line)");
  if (!lines.next()) return fail("the title line is missing");
  const auto mode = lines.words();
  if (!mode || (lower((*mode)[0]) != "ascii" && lower((*mode)[0]) != "binary"))
    return fail("the third line must be ASCII or BINARY");
  const bool binary = lower((*mode)[0]) == "binary";
  const auto dataset = lines.words();
  if (!dataset || dataset->size() != 2 || lower((*dataset)[0]) != "dataset")
    return fail("expected a DATASET line");
  if (lower((*dataset)[1]) != "structured_points")
    return make_error(ErrorCode::Unsupported, util::printable(path) + ": DATASET " + util::printable((*dataset)[1]) +
                                                  " is not supported (only STRUCTURED_POINTS, a regular grid)");

  SourceGeometry geometry;
  std::optional<glm::ivec3> dims;
  std::optional<std::uint64_t> points;
  std::optional<SampleType> type;
  int components = 1;
  bool color = false;
  // The geometry keywords, then POINT_DATA and the first array of it.
  while (!type) {
    const auto w = lines.words();
    if (!w) return fail("the file ends before its point data");
    const std::string key = lower((*w)[0]);
    const auto three = [&](auto& out, const char* what) -> Result<void> {
      if (w->size() != 4) return fail(std::string(what) + " needs three values");
      for (int a = 0; a < 3; ++a)
        if (!number((*w)[std::size_t(a) + 1], out[a])) return fail(std::string(what) + ": '" + util::printable((*w)[std::size_t(a) + 1]) + "' is not a number");
      return {};
    };
    if (key == "dimensions") {
      glm::ivec3 d;
      VKVOL_TRY(three(d, "DIMENSIONS"));
      if (d.x < 1 || d.y < 1 || d.z < 1) return fail("DIMENSIONS must be at least 1");
      dims = d;
    } else if (key == "spacing" || key == "aspect_ratio") {
      VKVOL_TRY(three(geometry.spacing, "SPACING"));
    } else if (key == "origin") {
      VKVOL_TRY(three(geometry.origin, "ORIGIN"));
    } else if (key == "point_data") {
      std::uint64_t n = 0;
      if (w->size() != 2 || !number((*w)[1], n)) return fail("POINT_DATA needs a count");
      points = n;
    } else if (key == "cell_data") {
      return make_error(ErrorCode::Unsupported, util::printable(path) + ": cell data is not supported (only point scalars)");
    } else if (key == "color_scalars") {
      // Unsigned bytes in BINARY files, fractions of 255 in ASCII ones (how VTK writes uchar data).
      if (!points) return fail("COLOR_SCALARS before POINT_DATA");
      if (w->size() != 3 || !number((*w)[2], components) || components < 1 || components > 4)
        return fail("COLOR_SCALARS needs a name and 1 to 4 values per point");
      type = SampleType::UInt8;
      color = true;
    } else if (key == "scalars" || key == "field") {
      if (!points) return fail(std::string(key == "scalars" ? "SCALARS" : "FIELD") + " before POINT_DATA");
      std::string type_name;
      if (key == "scalars") {
        if (w->size() < 3 || w->size() > 4) return fail("SCALARS needs a name, a type and optionally components");
        type_name = lower((*w)[2]);
        if (w->size() == 4 && (!number((*w)[3], components) || components < 1 || components > 4))
          return fail("SCALARS components must be 1 to 4");
        const auto table = lines.words();  // LOOKUP_TABLE name
        if (!table || lower((*table)[0]) != "lookup_table") return fail("SCALARS must be followed by LOOKUP_TABLE");
      } else {
        // FIELD name count, then per array: name components tuples type. The first array is used.
        const auto array = lines.words();
        std::uint64_t tuples = 0;
        if (!array || array->size() != 4 || !number((*array)[1], components) || !number((*array)[2], tuples) ||
            components < 1 || components > (1 << 16))
          return fail("a FIELD array line must be 'name components tuples type'");
        if (tuples != *points) return fail("the first FIELD array does not hold one tuple per point");
        type_name = lower((*array)[3]);
      }
      const auto t = std::find_if(std::begin(kTypes), std::end(kTypes), [&](const TypeName& n) { return type_name == n.name; });
      if (t == std::end(kTypes))
        return make_error(ErrorCode::Unsupported, util::printable(path) + ": legacy VTK type '" +
                                                      util::printable(type_name) + "' is not supported");
      type = t->type;
    } else {
      return make_error(ErrorCode::Unsupported, util::printable(path) + ": legacy VTK keyword '" +
                                                    util::printable((*w)[0]) + "' is not supported here");
    }
  }
  if (!dims) return fail("DIMENSIONS is missing");
  const std::uint64_t voxels = std::uint64_t(dims->x) * std::uint64_t(dims->y) * std::uint64_t(dims->z);
  if (*points != voxels)
    return fail("POINT_DATA " + std::to_string(*points) + " does not match DIMENSIONS (" + std::to_string(voxels) + " points)");
  VKVOL_ASSIGN(const int chosen, choose_component(components, component, path));
  geometry.dims = *dims;
  VKVOL_ASSIGN(const PlacedGeometry whole, place_axis_aligned(geometry, path));
  VKVOL_ASSIGN(const RegionRead part, region_read(whole, options, path));
  const PlacedGeometry& placed = part.placed;

  PayloadLayout layout;
  layout.dims = *dims;
  layout.type = *type;
  layout.components = components;
  layout.component = chosen;
  layout.big_endian = true;  // the legacy format's binary data is big-endian everywhere
  layout.encoding = binary ? PayloadEncoding::Raw : PayloadEncoding::Ascii;
  layout.offset = lines.offset();
  if (color && !binary) layout.ascii_scale = 255.0;
  layout.region = part.file;
  VKVOL_ASSIGN(Volume volume, read_payload(file, layout, placed.spacing, placed.origin));
  std::vector<std::string> notes;
  if (components > 1) notes.push_back("component " + std::to_string(chosen) + " of " + std::to_string(components));
  VKVOL_TRY(finish_volume(volume, placed, std::filesystem::path(path).filename().string() + " (legacy VTK)", std::move(notes)));
  return volume;
}

}  // namespace vkvol::io
