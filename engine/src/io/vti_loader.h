// VTK XML image data (.vti), one piece: point data in ASCII, inline base64 binary or the appended
// section (raw or base64), zlib-compressed or not, either byte order and header width, any number
// of components. (vkvol reads these itself: vtkXMLImageDataReader allocated what a compression
// header declared and returned cut files with the rest of the array unset, found by fuzz_vti.)
#pragma once

#include <string>

#include "vkvol/result.h"
#include "vkvol/volume.h"
#include "vkvol/volume_io.h"

namespace vkvol::io {

// LoadOptions::component selects one of several components (-1 requires a single one);
// LoadOptions::region keeps a part: raw appended data is read only over the part's slab, the
// other encodings are decoded as they stream and only the part is kept.
Result<Volume> load_vti(const std::string& path, const LoadOptions& options);

}  // namespace vkvol::io
