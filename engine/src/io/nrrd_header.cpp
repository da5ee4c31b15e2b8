#include "io/nrrd_header.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <vector>

#include "util/text.h"

namespace vkvol::io {
namespace {

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

std::vector<std::string> split_ws(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

bool parse_int(const std::string& s, long long& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && end == s.c_str() + s.size();
}

// "(a,b,c)" with exactly three finite numbers.
bool parse_vector3(const std::string& s, glm::dvec3& out) {
  if (s.size() < 2 || s.front() != '(' || s.back() != ')') return false;
  std::string body = s.substr(1, s.size() - 2);
  std::istringstream in(body);
  std::string part;
  int n = 0;
  while (std::getline(in, part, ',')) {
    double v = 0;
    if (n >= 3 || !parse_double(trim(part), v) || !std::isfinite(v)) return false;
    out[n++] = v;
  }
  return n == 3;
}

struct TypeName {
  const char* name;
  SampleType type;
};
// The spellings of the NRRD format's type field.
const TypeName kTypes[] = {
    {"signed char", SampleType::Int8}, {"int8", SampleType::Int8}, {"int8_t", SampleType::Int8},
    {"uchar", SampleType::UInt8}, {"unsigned char", SampleType::UInt8}, {"uint8", SampleType::UInt8},
    {"uint8_t", SampleType::UInt8},
    {"short", SampleType::Int16}, {"short int", SampleType::Int16}, {"signed short", SampleType::Int16},
    {"signed short int", SampleType::Int16}, {"int16", SampleType::Int16}, {"int16_t", SampleType::Int16},
    {"ushort", SampleType::UInt16}, {"unsigned short", SampleType::UInt16},
    {"unsigned short int", SampleType::UInt16}, {"uint16", SampleType::UInt16}, {"uint16_t", SampleType::UInt16},
    {"int", SampleType::Int32}, {"signed int", SampleType::Int32}, {"int32", SampleType::Int32},
    {"int32_t", SampleType::Int32},
    {"uint", SampleType::UInt32}, {"unsigned int", SampleType::UInt32}, {"uint32", SampleType::UInt32},
    {"uint32_t", SampleType::UInt32},
    {"longlong", SampleType::Int64}, {"long long", SampleType::Int64}, {"long long int", SampleType::Int64},
    {"signed long long", SampleType::Int64}, {"signed long long int", SampleType::Int64},
    {"int64", SampleType::Int64}, {"int64_t", SampleType::Int64},
    {"ulonglong", SampleType::UInt64}, {"unsigned long long", SampleType::UInt64},
    {"unsigned long long int", SampleType::UInt64}, {"uint64", SampleType::UInt64},
    {"uint64_t", SampleType::UInt64},
    {"float", SampleType::Float32}, {"double", SampleType::Float64},
};

}  // namespace

Result<NrrdHeader> parse_nrrd_header(std::string_view text, const std::string& path) {
  auto fail = [&](const std::string& what) { return make_error(ErrorCode::Parse, path + ": " + what); };
  if (text.substr(0, 4) != "NRRD") return fail("not a NRRD file (no NRRD magic)");

  // The header ends at the first blank line (the rule vtkNrrdReader uses), or at the end of a
  // detached header.
  std::size_t header_end = std::string_view::npos, data_offset = 0;
  for (std::size_t p = text.find('\n', 1); p != std::string_view::npos; p = text.find('\n', p + 1)) {
    if (p + 1 < text.size() && text[p + 1] == '\n') {
      header_end = p + 1;
      data_offset = p + 2;
      break;
    }
    if (p + 2 < text.size() && text[p + 1] == '\r' && text[p + 2] == '\n') {
      header_end = p + 1;
      data_offset = p + 3;
      break;
    }
  }
  const std::string_view header = text.substr(0, header_end);

  NrrdHeader h;
  int dimension = 0;
  std::vector<long long> sizes;
  std::vector<std::string> directions;
  std::vector<double> spacings;
  std::string data_file;
  std::set<std::string> seen_fields;

  std::size_t line_start = header.find('\n');
  int line_no = 1;
  while (line_start != std::string_view::npos && line_start + 1 < header.size()) {
    const std::size_t next = header.find('\n', line_start + 1);
    std::string line(header.substr(line_start + 1, next == std::string_view::npos ? std::string_view::npos
                                                                                 : next - line_start - 1));
    line_start = next;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) break;
    if (line[0] == '#') continue;
    const std::size_t colon = line.find(": ");
    if (colon == std::string::npos) {
      if (line.find(":=") != std::string::npos) continue;  // key/value pair
      return fail("line " + std::to_string(line_no) + " is not a NRRD field");
    }
    if (!seen_fields.insert(line.substr(0, colon)).second) {
      return fail("field '" + util::printable(line.substr(0, colon)) + "' appears twice");
    }
    const std::string field = line.substr(0, colon);
    const std::string value = trim(line.substr(colon + 2));
    const std::string where = "field '" + util::printable(field) + "'";
    if (field == "dimension") {
      long long d = 0;
      if (!parse_int(value, d)) return fail(where + " is not an integer");
      if (d != 3 && d != 4)
        return fail("only 3D NRRD files (or 4D with a leading component axis) are supported, dimension is " +
                    value);
      dimension = int(d);
    } else if (field == "sizes") {
      if (dimension == 0) return fail("'sizes' comes before 'dimension'");
      for (const auto& t : split_ws(value)) {
        long long s = 0;
        if (!parse_int(t, s) || s < 1 || s > (1 << 30)) return fail(where + " has an invalid size '" + t + "'");
        sizes.push_back(s);
      }
      if (int(sizes.size()) != dimension) return fail(where + " must list " + std::to_string(dimension) + " sizes");
    } else if (field == "spacings") {
      if (dimension == 0) return fail("'spacings' comes before 'dimension'");
      for (const auto& t : split_ws(value)) {
        double s = 0;
        if (!parse_double(t, s)) return fail(where + " has an invalid spacing '" + t + "'");
        spacings.push_back(s);
      }
      if (int(spacings.size()) != dimension)
        return fail(where + " must list " + std::to_string(dimension) + " spacings");
    } else if (field == "type") {
      h.has_type = false;
      for (const auto& t : kTypes)
        if (value == t.name) {
          h.type = t.type;
          h.has_type = true;
        }
      if (!h.has_type)
        return make_error(ErrorCode::Unsupported, path + ": unsupported NRRD type '" + util::printable(value) + "'");
    } else if (field == "encoding") {
      const std::string e = util::lower_ascii(value);
      if (e == "raw") h.encoding = "raw";
      else if (e == "ascii" || e == "txt" || e == "text") h.encoding = "ascii";
      else if (e == "gzip" || e == "gz") h.encoding = "gzip";
      else return make_error(ErrorCode::Unsupported, path + ": unsupported NRRD encoding '" + util::printable(value) + "'");
    } else if (field == "endian") {
      if (value != "little" && value != "big") return fail(where + " must be little or big");
      h.big_endian = value == "big";
    } else if (field == "data file" || field == "datafile") {
      // vtkNrrdReader treats several words as a file pattern for snprintf; only a plain name is
      // passed through.
      if (value.empty() || value.find_first_of(" \t%") != std::string::npos || value.rfind("LIST", 0) == 0)
        return make_error(ErrorCode::Unsupported,
                          path + ": only a single detached data file is supported, got '" + util::printable(value) + "'");
      data_file = value;
    } else if (field == "space") {
      if (value.find("time") != std::string::npos)
        return make_error(ErrorCode::Unsupported, path + ": NRRD spaces with time are not supported");
      // The anatomical spaces; scanner-xyz and the 3D-handed ones say nothing of the patient.
      const std::string space = util::lower_ascii(value);
      if (space == "right-anterior-superior" || space == "ras") {
        h.geometry.anatomy = AnatomicalFrame::ras();
      } else if (space == "left-anterior-superior" || space == "las") {
        h.geometry.anatomy = AnatomicalFrame{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}};
      } else if (space == "left-posterior-superior" || space == "lps") {
        h.geometry.anatomy = AnatomicalFrame::lps();
      }
    } else if (field == "space dimension") {
      if (value != "3") return make_error(ErrorCode::Unsupported, path + ": only a 3D NRRD space is supported");
    } else if (field == "space origin") {
      if (!parse_vector3(value, h.geometry.origin)) return fail(where + " must be (x,y,z)");
    } else if (field == "space directions") {
      directions = split_ws(value);
    } else if (field == "line skip" || field == "lineskip") {
      long long n = 0;
      if (!parse_int(value, n) || n < 0 || n > (1ll << 40)) return fail(where + " must be an integer >= 0");
      h.line_skip = std::uint64_t(n);
    } else if (field == "byte skip" || field == "byteskip") {
      long long n = 0;
      if (!parse_int(value, n) || n < -1 || n > (1ll << 50)) return fail(where + " must be an integer >= -1");
      h.byte_skip = n;
    }
    // Other fields (kinds, units, labels, content, ...) do not change the layout.
  }

  if (dimension == 0) return fail("missing field 'dimension'");
  if (sizes.empty()) return fail("missing field 'sizes'");
  if (!h.has_type) return fail("missing field 'type'");
  if (h.encoding.empty()) return fail("missing field 'encoding'");
  // Skipping bytes of a decompressed or ASCII stream is rare enough to refuse clearly.
  if (h.byte_skip != 0 && h.encoding != "raw")
    return make_error(ErrorCode::Unsupported, path + ": NRRD byte skip is supported with raw encoding only");
  // A 'dimension' repeated after 'sizes' or 'spacings' would leave them too short to index.
  if (int(sizes.size()) != dimension) return fail("field 'sizes' must list " + std::to_string(dimension) + " sizes");
  if (!spacings.empty() && int(spacings.size()) != dimension)
    return fail("field 'spacings' must list " + std::to_string(dimension) + " spacings");
  const int first = dimension - 3;  // index of the first spatial axis
  h.components = dimension == 4 ? int(sizes[0]) : 1;
  for (int a = 0; a < 3; ++a) h.geometry.dims[a] = int(sizes[first + a]);
  h.dims = h.geometry.dims;

  if (!directions.empty()) {
    if (int(directions.size()) != dimension)
      return fail("field 'space directions' must list " + std::to_string(dimension) + " entries");
    if (dimension == 4 && directions[0] != "none")
      return fail("field 'space directions' must be 'none' for the component axis");
    for (int a = 0; a < 3; ++a) {
      glm::dvec3 v{0.0};
      if (!parse_vector3(directions[first + a], v))
        return fail("field 'space directions' entry '" + directions[first + a] + "' must be (x,y,z)");
      const double len = glm::length(v);
      if (len == 0.0) return fail("field 'space directions' has a zero vector");
      h.geometry.spacing[a] = len;
      for (int r = 0; r < 3; ++r) h.geometry.direction[r * 3 + a] = v[r] / len;
    }
  } else if (!spacings.empty()) {
    for (int a = 0; a < 3; ++a) h.geometry.spacing[a] = spacings[first + a];
  }

  if (data_file.empty()) {
    if (header_end == std::string_view::npos) return fail("no blank line ends the header and no data file is named");
    h.data_file = path;
    h.data_offset = data_offset;
  } else {
    const std::filesystem::path df(data_file);
    h.data_file = df.is_absolute() ? data_file : (std::filesystem::path(path).parent_path() / df).string();
    h.data_offset = 0;
  }
  return h;
}

}  // namespace vkvol::io
