// Helpers shared by every volume loader: placing a source grid in the world with positive
// spacing, type conversion and the non-finite voxel rule.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol::io {

// A source grid as a file describes it: world(ijk) = origin + direction * (spacing ⊙ ijk).
struct SourceGeometry {
  glm::ivec3 dims{0};
  glm::dvec3 spacing{1.0};  // may be negative
  glm::dvec3 origin{0.0};
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major 3x3
};

// The same grid with positive spacing; `flip[a]` says the data must be mirrored on axis a so
// that the world box is unchanged.
struct PlacedGeometry {
  glm::dvec3 spacing{1.0};
  glm::dvec3 origin{0.0};
  std::array<bool, 3> flip{false, false, false};
};

// Fails with Unsupported for a rotated (non-diagonal) direction matrix and with Parse for
// zero or non-finite spacing/origin. `name` is the file, for messages.
Result<PlacedGeometry> place_axis_aligned(const SourceGeometry& source, const std::string& name);

// Mirrors the voxels of `volume` along `axis` (0 = x).
void flip_axis(Volume& volume, int axis);

// Applies the flips of `placed` and returns the notes ("flipped x,z") for the description.
std::vector<std::string> apply_flips(Volume& volume, const PlacedGeometry& placed);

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

// What every loader does last: mirror the flipped axes, apply the non-finite voxel rule and
// describe the volume ("head.nrrd (NRRD), component 1 of 3, flipped y").
void finish_volume(Volume& volume, const PlacedGeometry& placed, const std::string& label,
                   std::vector<std::string> notes);

}  // namespace vkvol::io
