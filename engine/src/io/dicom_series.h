// A directory of DICOM files as one volume, read through VTK (the only format vkvol reads
// through VTK; this file and its .cpp are the only ones that include it). Slices are sorted by
// image position; only axis-aligned, evenly spaced series are accepted.
#pragma once

#include <string>

#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol::io {

// `component` selects one of several components; -1 requires a single one.
Result<Volume> load_dicom_series(const std::string& directory, int component);

}  // namespace vkvol::io
