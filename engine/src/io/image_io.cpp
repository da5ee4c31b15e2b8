// write_image: validation, dispatch by extension, and the write-then-rename that keeps a failed
// write from leaving anything at the destination.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

#include "io/image_writers.h"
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

// Creates an empty file with a fresh name next to `path` so the final rename stays within one
// file system.
Result<std::string> create_temporary_beside(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  static std::atomic<unsigned> counter{0};
  std::random_device rd;
  for (int attempt = 0; attempt < 16; ++attempt) {
    const fs::path tmp = dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                                std::to_string(counter++) + "-" + std::to_string(rd() % 100000));
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::close(fd);
      return tmp.string();
    }
    if (errno != EEXIST) return make_error(ErrorCode::Io, "cannot write " + path + ": " + std::strerror(errno));
  }
  return make_error(ErrorCode::Io, "cannot write " + path + ": no free temporary name");
}

}  // namespace

Result<void> write_image(const std::string& path, const Image& image, ExrPixelType exr_type) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".exr" && ext != ".png")
    return make_error(ErrorCode::InvalidArgument,
                      path + ": unknown image format '" + ext + "'; supported: .exr, .png");
  std::string why;
  // A NaN in a file outlives the bug that made it, so a bad image never reaches the disk.
  if (!image_is_valid(image, why)) return make_error(ErrorCode::Internal, "refusing to write " + path + ": " + why);

  VKVOL_ASSIGN(const std::string tmp, create_temporary_beside(path));
  Result<void> written = ext == ".exr" ? io::write_exr_file(tmp, path, image, exr_type)
                                       : io::write_png_file(tmp, path, image);
  if (written.ok() && std::rename(tmp.c_str(), path.c_str()) != 0)
    written = make_error(ErrorCode::Io, "cannot write " + path + ": " + std::strerror(errno));
  if (!written.ok()) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
  }
  return written;
}

}  // namespace vkvol
