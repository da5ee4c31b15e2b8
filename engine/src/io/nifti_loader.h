// NIfTI-1 and NIfTI-2 volumes (.nii, .nii.gz; one file, header and data): every integer and float
// sample type, either byte order, the scl_slope/scl_inter scaling the standard defines, and the
// dimensions past the third as separate volumes (choose one with `component`). Voxel axes are
// taken as stored with |pixdim| spacing; the qform/sform orientation is not applied. (vkvol reads
// NIfTI itself: vtkNIFTIImageReader crashes on hostile headers, found by fuzz_nifti.)
#pragma once

#include <string>

#include "vkvol/result.h"
#include "vkvol/volume.h"
#include "vkvol/volume_io.h"

namespace vkvol::io {

// LoadOptions::component selects one volume of a 4D (or higher) file (-1 requires a single one);
// LoadOptions::region keeps a part (an uncompressed file is read over the part's z slab only).
Result<Volume> load_nifti_volume(const std::string& path, const LoadOptions& options);

}  // namespace vkvol::io
