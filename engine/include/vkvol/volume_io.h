// Loading volumes: files (through VTK, hidden behind this header), raw bricks and built-in
// procedural volumes.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <string_view>

#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol {

// Describes a headerless raw file: dims and type are required.
struct RawLayout {
  glm::ivec3 dims{0};
  std::string type;               // uint8 int8 uint16 int16 uint32 int32 float32 float64
  glm::dvec3 spacing{1.0};
  glm::dvec3 origin{0.0};
  bool big_endian = false;
  std::uint64_t header_bytes = 0;  // bytes to skip before the data
};

struct LoadOptions {
  RawLayout raw;        // used for .raw files (and any file when raw.dims is set)
  int component = -1;   // multi-component data: which one; -1 requires a single component
};

// `source` is a file path or a built-in name "demo:NAME[?n=N]". Formats by extension: .vti,
// .vtk (legacy structured points), .mha/.mhd, .nrrd/.nhdr, .raw, or a directory of DICOM files.
Result<Volume> load_volume(const std::string& source, const LoadOptions& options = {});

// Built-in procedural volumes, deterministic at any resolution:
//   demo:cloud            soft blobs of varying density
//   demo:marschner-lobb   the Marschner–Lobb test signal (fM = 6, α = 0.25)
//   demo:shell            a spherical shell with smooth edges
//   demo:wax              a block with rounded edges (the wax block of Kniss et al. 2002)
// `spec` is "demo:NAME" with optional "?n=N" (cubic resolution; default 64).
Result<Volume> make_demo_volume(std::string_view spec);
bool is_demo_source(std::string_view source);

}  // namespace vkvol
