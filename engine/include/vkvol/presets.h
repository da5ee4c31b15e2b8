// Named transfer functions (`--tf NAME`, `vkvol presets`) and the one vkvol renders a volume with
// when none is given (the rule and its reasoning are in docs/FORMATS.md). The CT presets are in
// Hounsfield units; the others are placed from the volume's histogram. Opacity is per voxel: the
// reference length is the volume's smallest spacing.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "vkvol/histogram.h"
#include "vkvol/math.h"
#include "vkvol/result.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol {

struct Preset {
  std::string_view name;
  std::string_view summary;  // one line, as `vkvol presets` prints it
};

// Every preset, in the order `vkvol presets` lists them.
std::span<const Preset> presets();
const Preset* find_preset(std::string_view name);

// The preset fitted to `volume`; InvalidArgument naming the presets for an unknown name.
Result<TransferFunction> make_preset(std::string_view name, const Volume& volume);
// The same from a volume's histogram and voxel spacing (for a VolumeView: Histogram::of(view)).
Result<TransferFunction> make_preset(std::string_view name, const Histogram& histogram, glm::dvec3 spacing);

// What vkvol renders a volume with when no transfer function is given, and why.
struct DefaultTransfer {
  TransferFunction tf;
  std::string preset;  // the preset it is ("auto", "ct-bone")
  std::string reason;  // one line: what in the data chose it
};
DefaultTransfer default_transfer_function(const Volume& volume);
DefaultTransfer default_transfer_function(const Histogram& histogram, glm::dvec3 spacing);

// Whether the values look like CT in Hounsfield units: air near −1000 (at least 2 % of the voxels
// within ±100 of it), soft tissue and water near 0 (at least 1 % within ±200), nothing below
// −3100 and a maximum of at least 300.
bool looks_like_ct(const Histogram& histogram);

}  // namespace vkvol
