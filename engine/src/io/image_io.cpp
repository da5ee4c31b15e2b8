// write_image(s): validation and dispatch by extension; io/atomic_output does the writing.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <vector>

#include "io/atomic_output.h"
#include "io/image_writers.h"
#include "util/text.h"
#include "vkvol/image.h"

namespace vkvol {
namespace {

bool image_is_valid(const Image& image, std::string& why) {
  if (image.width <= 0 || image.height <= 0) {
    why = "image size " + std::to_string(image.width) + "x" + std::to_string(image.height) + " is empty";
    return false;
  }
  if (image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4) {
    why = "rgba holds " + std::to_string(image.rgba.size()) + " floats, expected width*height*4";
    return false;
  }
  const auto bad = std::find_if(image.rgba.begin(), image.rgba.end(), [](float v) { return !std::isfinite(v); });
  if (bad != image.rgba.end()) {
    const std::size_t i = std::size_t(bad - image.rgba.begin()) / 4;
    why = "non-finite value at pixel (" + std::to_string(i % std::size_t(image.width)) + ", " +
          std::to_string(i / std::size_t(image.width)) + ")";
    return false;
  }
  return true;
}

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

Result<void> check_extensions(std::span<const std::string> paths) {
  for (const std::string& path : paths) {
    const std::string ext = extension_of(path);
    if (ext != ".exr" && ext != ".png")
      return make_error(ErrorCode::InvalidArgument,
                        util::printable(path) + ": unknown image format '" + util::printable(ext) +
                            "'; supported: .exr, .png");
  }
  return {};
}

Result<void> write_file(const std::string& temporary, const std::string& path, const Image& image,
                        ExrPixelType exr_type) {
  return extension_of(path) == ".exr" ? io::write_exr_file(temporary, path, image, exr_type)
                                      : io::write_png_file(temporary, path, image);
}

}  // namespace

Result<void> write_image_sequence(std::span<const std::vector<std::string>> paths,
                                  const std::function<Result<Image>(int frame)>& render, ExrPixelType exr_type) {
  for (const std::vector<std::string>& frame_paths : paths) VKVOL_TRY(check_extensions(frame_paths));
  // The frame whose files are being written; each is rendered when its first file is due.
  int current = -1;
  Image image;
  std::vector<io::PendingOutput> outputs;
  for (std::size_t f = 0; f < paths.size(); ++f)
    for (const std::string& path : paths[f])
      outputs.push_back({path, [&, f, path](const std::string& temporary) -> Result<void> {
                           if (current != int(f)) {
                             VKVOL_ASSIGN(image, render(int(f)));
                             current = int(f);
                             std::string why;
                             if (!image_is_valid(image, why))
                               return make_error(ErrorCode::Internal,
                                                 "refusing to write " + util::printable(path) + ": " + why);
                           }
                           return write_file(temporary, path, image, exr_type);
                         }});
  return io::commit_outputs(outputs);
}

Result<void> write_images(std::span<const std::string> paths, const Image& image, ExrPixelType exr_type) {
  VKVOL_TRY(check_extensions(paths));
  std::string why;
  // A NaN in a file outlives the bug that made it, so a bad image never reaches the disk.
  if (!image_is_valid(image, why))
    return make_error(ErrorCode::Internal, "refusing to write " + util::printable(paths.empty() ? "" : paths[0]) +
                                               ": " + why);

  std::vector<io::PendingOutput> outputs;
  for (const std::string& path : paths)
    outputs.push_back({path, [&image, exr_type, path](const std::string& temporary) {
                         return write_file(temporary, path, image, exr_type);
                       }});
  return io::commit_outputs(outputs);
}

Result<void> write_image(const std::string& path, const Image& image, ExrPixelType exr_type) {
  return write_images(std::span<const std::string>(&path, 1), image, exr_type);
}

}  // namespace vkvol
