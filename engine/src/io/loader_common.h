// Helpers shared by every volume loader: placing a source grid in the world with positive
// spacing, type conversion and the non-finite voxel rule.
#pragma once

#include "vkvol/volume_io.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol::io {

// A source grid as a file describes it: world(ijk) = origin + direction * (spacing ⊙ ijk), the
// world being the file's physical space (its patient space for medical formats).
struct SourceGeometry {
  glm::ivec3 dims{0};
  glm::dvec3 spacing{1.0};  // may be negative
  glm::dvec3 origin{0.0};
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major 3x3: column c is source axis c
  std::optional<AnatomicalFrame> anatomy;  // the patient's directions in that space, when the format says
};

// The same grid on the world axes with positive spacing. World axis w holds source axis
// `source_axis[w]`, running against it when `flip[w]`; the world box is the source's.
struct PlacedGeometry {
  glm::ivec3 dims{1};  // per world axis
  glm::dvec3 spacing{1.0};
  glm::dvec3 origin{0.0};
  std::array<int, 3> source_axis{0, 1, 2};
  std::array<bool, 3> flip{false, false, false};
  // How far the direction matrix is from the axis-aligned grid used, in degrees: rotated data up to
  // kMaxRotationDeg is shown on the nearest axis-aligned grid (and says so in its description).
  double rotation_deg = 0.0;
  std::optional<AnatomicalFrame> anatomy;

  bool permuted() const { return source_axis != std::array<int, 3>{0, 1, 2}; }
};
inline constexpr double kMaxRotationDeg = 30.0;

// Places the grid on the world axes: each source axis goes to the world axis its direction is
// nearest, flipped where it runs backwards. Fails with Unsupported for a grid rotated more than
// kMaxRotationDeg from every axis-aligned one, with Parse for zero or non-finite spacing/origin.
// `name` is the file, for messages.
Result<PlacedGeometry> place_axis_aligned(const SourceGeometry& source, const std::string& name);

// LoadOptions::region for a file placed as `placed`: the part to read in the file's axes (none:
// all of it), and the placed geometry of that part for finish_volume. Fails on a region outside
// the volume.
struct RegionRead {
  std::optional<VoxelRegion> file;
  PlacedGeometry placed;
};
Result<RegionRead> region_read(const PlacedGeometry& placed, const LoadOptions& options, const std::string& name);
// The region of an already loaded volume, for the formats that cannot read a part alone.
Result<Volume> cut_region(Volume volume, const LoadOptions& options, const std::string& name);

// Mirrors the voxels of `volume` along `axis` (0 = x).
void flip_axis(Volume& volume, int axis);

// Replaces NaN/Inf voxels of a Float32 volume (see the rule at the definition) and returns how
// many were replaced; other types have none.
std::size_t replace_non_finite(Volume& volume);

// "name (Format), note, note".
std::string make_description(const std::string& base, const std::vector<std::string>& notes);

// Narrows to float; a finite value beyond the float range becomes ±Inf (and is then handled
// by replace_non_finite) rather than being undefined behaviour.
inline float to_float(double v) {
  constexpr double kMax = double(std::numeric_limits<float>::max());
  if (std::isfinite(v) && std::fabs(v) > kMax)
    return v > 0 ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
  return static_cast<float>(v);
}

// Volumes beyond this many voxels are refused before any allocation (4 Gi float voxels is the
// 16 GiB host limit of Volume::create).
inline constexpr unsigned long long kMaxVoxels = 1ull << 32;

std::string dims_string(glm::ivec3 dims);

// The component to keep of `components` per voxel: `requested`, or 0 for single-component data;
// fails when several exist and none was chosen, or the choice is out of range.
Result<int> choose_component(int components, int requested, const std::string& name);

// What every loader does last, on the volume read in the source's axis order: put the axes on
// the world's (reorder, mirror), apply the non-finite voxel rule, keep the anatomical frame and
// describe the volume ("head.nrrd (NRRD), component 1 of 3, flipped y").
Result<void> finish_volume(Volume& volume, const PlacedGeometry& placed, const std::string& label,
                           std::vector<std::string> notes);

}  // namespace vkvol::io
