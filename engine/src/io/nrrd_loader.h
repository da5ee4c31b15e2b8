// NRRD volumes (.nrrd with the data attached, .nhdr with a detached data file): raw, ASCII or
// gzip encoding, either byte order, line and byte skips, a leading component axis.
#pragma once

#include "vkvol/volume_io.h"

#include <string>

#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol::io {

// `component` selects one of several components; -1 requires a single one.
Result<Volume> load_nrrd_volume(const std::string& path, const LoadOptions& options);

}  // namespace vkvol::io
