// Volume formats read through VTK. This header is VTK-free so the dispatcher need not see VTK.
#pragma once

#include <string>

#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol::io {

// Nifti: .nii / .nii.gz; voxel axes are taken as stored with pixdim spacing (the qform/sform
// orientation is not applied). NRRD and MetaImage are read by vkvol itself (nrrd_loader.h,
// meta_image_loader.h).
enum class VtkFormat { XmlImageData, LegacyVtk, Nifti, DicomSeries };

// Reads `path` (a directory for DicomSeries). `component` selects one of several components;
// -1 requires a single one.
Result<Volume> load_vtk_volume(const std::string& path, VtkFormat format, int component);

}  // namespace vkvol::io
