// Transfer functions from other tools, as those tools define them (docs/FORMATS.md):
//   - ParaView colour/opacity presets (JSON): RGBPoints in the preset's colour space (RGB, Lab,
//     Diverging, HSV) and Points with VTK's midpoint/sharpness curves; a preset whose values all
//     lie in [-1, 1] is rescaled onto the data range, as ParaView does when it applies one;
//   - 3D Slicer volume properties: .vp files and the <VolumeProperty> entries of a presets file.
// Colours are display (sRGB) values in both tools and become linear here. Opacity is per VTK's
// unit distance, 1 world unit unless changed, which becomes the reference length. What a file asks
// for that vkvol does not apply (gradient opacity, Phong shading parameters) goes to `warnings`.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "scene/json_util.h"
#include "vkvol/transfer_function.h"

namespace vkvol::transfer_import {

// A JSON document in ParaView's preset form: an array of presets, or one with RGBPoints.
bool is_paraview_preset(const json_util::Json& j);
// `entry`: the preset's "Name" when the file holds several; empty takes the only one.
Result<TransferFunction> from_paraview(const json_util::Json& j, std::string_view entry, std::string_view source,
                                       std::vector<std::string>& warnings);

Result<TransferFunction> from_slicer_vp(std::string_view text, std::string_view source,
                                        std::vector<std::string>& warnings);
// `entry`: the VolumeProperty's name ("CT-Bone"); empty takes the only one.
Result<TransferFunction> from_slicer_presets(std::string_view text, std::string_view entry, std::string_view source,
                                             std::vector<std::string>& warnings);

// VTK's piecewise-function curve between two nodes at fraction s of the way, shaped by the first
// node's midpoint and sharpness (sharpness 0: linear, 1: a step at the midpoint).
double vtk_piecewise(double y1, double y2, double s, double midpoint, double sharpness);

}  // namespace vkvol::transfer_import
