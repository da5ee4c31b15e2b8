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
  // A pixel outside width x height is a contract violation (vkvol/result.h): the process aborts.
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

// Each n×n block of `image` averaged into one pixel (premultiplied, so a plain mean): what
// RenderSettings::supersample does to a render. The size must divide by n (asserted; release
// builds drop the remainder).
Image box_filtered(const Image& image, int n);

// Memory the application owns that a render writes into (Engine::render with a PixelBuffer), or
// an Image is copied into (copy_pixels): `height` rows of `width` pixels, row 0 at the top, each
// row `row_stride_bytes` after the previous one.
enum class PixelFormat {
  RgbaFloat32,  // 4 floats: linear, premultiplied, as Image holds them
  Rgba8Srgb,    // 4 bytes: sRGB-encoded colour with straight alpha, exactly as the PNG writer
                // encodes (a fully transparent pixel is black)
};
std::size_t pixel_size_bytes(PixelFormat format);

struct PixelBuffer {
  void* data = nullptr;
  PixelFormat format = PixelFormat::RgbaFloat32;
  int width = 0, height = 0;
  std::size_t row_stride_bytes = 0;  // 0: packed rows (width · pixel size); else at least that
  // Non-null data, positive size, a known format and a stride that holds a row.
  Result<void> validate() const;
};

// Writes `image` into `out` in out's format. Fails, writing nothing, when the buffer is invalid,
// its size differs from the image's, or the image holds a value that is not finite.
Result<void> copy_pixels(const Image& image, const PixelBuffer& out);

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
