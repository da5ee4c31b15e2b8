// Loading volumes: files (vkvol's own readers, and VTK for DICOM, hidden behind this header), raw
// bricks and built-in procedural volumes.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vkvol/math.h"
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

// Voxels [first, end) of a volume, in the loaded volume's indices (after orientation).
struct VoxelRegion {
  glm::ivec3 first{0}, end{0};
};

struct LoadOptions {
  RawLayout raw;        // used for .raw files (and any file when raw.dims is set)
  int component = -1;   // multi-component data: which one; -1 requires a single component
  // Part of the volume to keep, chosen once the file says how large it is (a brick of it,
  // vkvol/bricks.h): the loaded volume is that part, its origin at the part's first voxel. Raw,
  // NRRD, MetaImage, legacy VTK, VTI and NIfTI files hold only the part in memory, and read only
  // its z slab where the samples are raw (compressed, base64 and ASCII data are decoded whole,
  // the rest dropped as it streams by); DICOM series and demo volumes are loaded whole and cut.
  std::function<Result<VoxelRegion>(glm::ivec3 dims)> region;
};

// `source` is a file path or a built-in name "demo:NAME[?n=N]". Formats by extension: .vti,
// .vtk (legacy structured points), .mha/.mhd, .nrrd/.nhdr, .nii/.nii.gz, .raw, or a directory
// of DICOM files. Only regular files are read; what a header declares is checked against the
// file's size before memory is allocated for it.
Result<Volume> load_volume(const std::string& source, const LoadOptions& options = {});

// Whether `source` names a volume by its form alone: demo:NAME, or a path ending in one of the
// volume extensions above (case-insensitive). A directory is a volume too, but only on disk.
bool is_volume_source(std::string_view source);
// The volume extensions load_volume reads, as ".vti", ".nii.gz", ...
std::span<const std::string_view> volume_extensions();
// The sample types of a headerless raw file.
std::span<const std::string_view> raw_sample_types();

// Built-in procedural volumes, deterministic at any resolution:
//   demo:cloud            soft blobs of varying density
//   demo:marschner-lobb   the Marschner–Lobb test signal (fM = 6, α = 0.25)
//   demo:shell            a spherical shell with smooth edges
//   demo:wax              a block with rounded edges (the wax block of Kniss et al. 2002)
// `spec` is "demo:NAME" with optional "?n=N" (cubic resolution; default 64).
Result<Volume> make_demo_volume(std::string_view spec);
bool is_demo_source(std::string_view source);
std::vector<std::string_view> demo_volume_names();

}  // namespace vkvol
