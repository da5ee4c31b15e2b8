// Format writers behind write_image. Each writes a complete file at `path` (a temporary name
// chosen by write_image) and reports failures as Io errors naming `display_path`.
#pragma once

#include <string>

#include "vkvol/image.h"
#include "vkvol/result.h"

namespace vkvol::io {

Result<void> write_exr_file(const std::string& path, const std::string& display_path, const Image& image,
                            ExrPixelType type);
Result<void> write_png_file(const std::string& path, const std::string& display_path, const Image& image);

}  // namespace vkvol::io
