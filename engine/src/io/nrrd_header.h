// A strict NRRD header parser. vtkNrrdReader reads the data, but it guesses layouts (a first
// axis of size <= 9 becomes components), ignores orientation and trusts malformed headers, so
// every header is checked here first and the geometry comes from this parse.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "io/loader_common.h"
#include "vkvol/result.h"

namespace vkvol::io {

struct NrrdHeader {
  glm::ivec3 dims{0};
  int components = 1;            // a 4D file's leading axis
  std::string type;              // canonical: int8 uint8 int16 uint16 int32 uint32 int64 uint64 float double
  std::size_t type_size = 0;
  std::string encoding;          // raw, ascii or gzip
  std::string data_file;         // absolute or relative to the working dir; the header file itself if attached
  std::uint64_t data_offset = 0; // where the data starts in data_file
  bool left_handed_space = false;  // vtkNrrdReader reads such files bottom row first
  SourceGeometry geometry;
};

// `text` is the start of the file (at least the whole header); `path` names it in messages and
// anchors a detached data file.
Result<NrrdHeader> parse_nrrd_header(std::string_view text, const std::string& path);

}  // namespace vkvol::io
