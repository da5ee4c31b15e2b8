// Image: linear, premultiplied RGBA in float, row 0 at the top.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "vkvol/math.h"
#include "vkvol/result.h"

namespace vkvol {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgba;  // width*height*4, premultiplied

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0.0f) {}
  glm::vec4 pixel(int x, int y) const;
  void set_pixel(int x, int y, glm::vec4 v);
  bool all_finite() const;
};

// Error of `test` against `reference` over all four channels. The sizes must match (asserted;
// release builds report infinite errors). PSNR is capped at 999 dB, so identical images give 999.
struct ImageError {
  double rmse = 0.0;
  double relative_rmse = 0.0;  // rmse / rms(reference)
  double psnr_db = 0.0;        // against a peak of max(1, max(reference))
  double max_abs[4] = {0, 0, 0, 0};
};
ImageError compare_images(const Image& test, const Image& reference);

enum class ExrPixelType { Half, Float };

// Writes by extension: .exr (linear premultiplied RGBA, half or float) or .png (8-bit sRGB,
// straight alpha). The file is written under a temporary name beside `path` and renamed, so a
// failure leaves nothing new at `path` and a file that was there untouched. Overwriting keeps the
// existing file's permission bits; a new file gets 0666 less the umask, as `cp` would.
Result<void> write_image(const std::string& path, const Image& image,
                         ExrPixelType exr_type = ExrPixelType::Half);
// The same image to several paths, all or nothing: every temporary is written before any is
// renamed into place, and a failure at any step restores every path to what it was.
// remove_unfinished_writes (vkvol/output.h) cleans up after a signal.
Result<void> write_images(std::span<const std::string> paths, const Image& image,
                          ExrPixelType exr_type = ExrPixelType::Half);
// A sequence of frames (a turntable), all or nothing: frame i goes to every path of paths[i].
// `render(i)` is called once per frame, in order, as its files come due, so one frame is held in
// memory at a time; every file is complete before any replaces what was at its path, and a
// failure at any frame (rendering or writing) leaves every path as it was.
Result<void> write_image_sequence(std::span<const std::vector<std::string>> paths,
                                  const std::function<Result<Image>(int frame)>& render,
                                  ExrPixelType exr_type = ExrPixelType::Half);
// Reads an .exr written by vkvol or another tool (for --reference images and tests).
Result<Image> read_exr(const std::string& path);

}  // namespace vkvol
