// A strict NRRD header parser: the layout, encoding and geometry of a NRRD file, every field
// checked. The payload is read by io/payload (raw, ASCII or gzip, attached or detached).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "io/loader_common.h"
#include "io/payload.h"
#include "vkvol/result.h"

namespace vkvol::io {

struct NrrdHeader {
  glm::ivec3 dims{0};
  int components = 1;            // a 4D file's leading axis
  SampleType type = SampleType::UInt8;
  bool has_type = false;
  std::string encoding;          // raw, ascii or gzip
  bool big_endian = false;       // 'endian: big' (multi-byte raw and gzip samples)
  std::string data_file;         // absolute or relative to the working dir; the header file itself if attached
  std::uint64_t data_offset = 0; // where the data starts in data_file (before line/byte skip)
  std::uint64_t line_skip = 0;   // lines of data_file to skip before the data
  std::int64_t byte_skip = 0;    // bytes to skip after the lines; -1: the raw data ends the file
  SourceGeometry geometry;
};

// `text` is the start of the file (at least the whole header); `path` names it in messages and
// anchors a detached data file.
Result<NrrdHeader> parse_nrrd_header(std::string_view text, const std::string& path);

}  // namespace vkvol::io
