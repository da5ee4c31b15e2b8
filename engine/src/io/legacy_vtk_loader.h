// Legacy VTK files (.vtk) holding STRUCTURED_POINTS: ASCII or BINARY (big-endian, as the format
// defines), point data given as SCALARS, COLOR_SCALARS or the first FIELD array, with any number
// of components. (vkvol reads these itself: vtkStructuredPointsReader crashes on hostile headers, found by
// fuzz_legacy_vtk.)
#pragma once

#include "vkvol/volume_io.h"

#include <string>

#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol::io {

// `component` selects one of several components; -1 requires a single one.
Result<Volume> load_legacy_vtk(const std::string& path, const LoadOptions& options);

}  // namespace vkvol::io
