// Volume formats read through VTK. This header is VTK-free so the dispatcher need not see VTK.
#pragma once

#include <string>

#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol::io {

// NRRD, MetaImage, NIfTI and legacy VTK are read by vkvol itself (nrrd_loader.h,
// meta_image_loader.h, nifti_loader.h, legacy_vtk_loader.h): VTK's readers for them accepted
// corrupt data or crashed on hostile headers.
enum class VtkFormat { XmlImageData, DicomSeries };

// Reads `path` (a directory for DicomSeries). `component` selects one of several components;
// -1 requires a single one.
Result<Volume> load_vtk_volume(const std::string& path, VtkFormat format, int component);

}  // namespace vkvol::io
