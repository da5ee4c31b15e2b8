// MetaImage volumes (.mha with the data attached, .mhd with a detached data file): binary or
// ASCII samples, zlib-compressed or not, interleaved channels, either byte order.
#pragma once

#include "vkvol/volume_io.h"

#include <string>

#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol::io {

// `component` selects one of several channels; -1 requires a single one.
Result<Volume> load_meta_image(const std::string& path, const LoadOptions& options);

}  // namespace vkvol::io
