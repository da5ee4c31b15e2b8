#include "vkvol/image.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "scene/pixel_encoding.h"

namespace vkvol {

std::size_t pixel_size_bytes(PixelFormat format) {
  switch (format) {
    case PixelFormat::RgbaFloat32: return 4 * sizeof(float);
    case PixelFormat::Rgba8Srgb: return 4;
  }
  return 0;
}

Result<void> PixelBuffer::validate() const {
  auto bad = [](const std::string& what) { return make_error(ErrorCode::InvalidArgument, "pixel buffer: " + what); };
  const std::size_t pixel = pixel_size_bytes(format);
  if (pixel == 0) return bad("format " + std::to_string(int(format)) + " is not a PixelFormat");
  if (!data) return bad("data is null");
  if (width < 1 || height < 1)
    return bad("size must be positive, got " + std::to_string(width) + "x" + std::to_string(height));
  if (row_stride_bytes != 0 && row_stride_bytes < std::size_t(width) * pixel)
    return bad("row_stride_bytes " + std::to_string(row_stride_bytes) + " is less than a row of " +
               std::to_string(width) + " pixels (" + std::to_string(std::size_t(width) * pixel) + " bytes)");
  return {};
}

namespace {
// IEC 61966-2-1 encoding, not a 2.2 power.
double srgb_encode(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}
std::uint8_t to_byte(double v) { return std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }
}  // namespace

std::array<std::uint8_t, 4> encode_srgb8(const float* p) {
  std::array<std::uint8_t, 4> out;
  const double a = std::clamp(double(p[3]), 0.0, 1.0);
  for (int c = 0; c < 3; ++c) {
    // Premultiplied in, straight out; a fully transparent pixel has no colour.
    const double straight = a > 0.0 ? double(p[c]) / a : 0.0;
    out[std::size_t(c)] = to_byte(srgb_encode(std::clamp(straight, 0.0, 1.0)));
  }
  out[3] = to_byte(a);
  return out;
}

void write_pixel_row(const PixelBuffer& out, int y, const float* rgba) {
  const std::size_t pixel = pixel_size_bytes(out.format);
  const std::size_t stride = out.row_stride_bytes ? out.row_stride_bytes : std::size_t(out.width) * pixel;
  auto* row = static_cast<std::byte*>(out.data) + std::size_t(y) * stride;
  if (out.format == PixelFormat::RgbaFloat32) {
    std::memcpy(row, rgba, std::size_t(out.width) * pixel);
    return;
  }
  for (int x = 0; x < out.width; ++x) std::memcpy(row + std::size_t(x) * 4, encode_srgb8(rgba + 4 * x).data(), 4);
}

Result<void> copy_pixels(const Image& image, const PixelBuffer& out) {
  VKVOL_TRY(out.validate());
  if (out.width != image.width || out.height != image.height)
    return make_error(ErrorCode::InvalidArgument, "pixel buffer: size " + std::to_string(out.width) + "x" +
                                                      std::to_string(out.height) + " differs from the image's " +
                                                      std::to_string(image.width) + "x" + std::to_string(image.height));
  if (!image.all_finite()) return make_error(ErrorCode::InvalidArgument, "copy_pixels: the image holds a non-finite value");
  for (int y = 0; y < image.height; ++y) write_pixel_row(out, y, image.rgba.data() + std::size_t(y) * image.width * 4);
  return {};
}

namespace {
// PSNR of identical images is infinite; outputs (JSON, logs) get a finite cap (±) instead.
constexpr double kMaxPsnrDb = 999.0;
}  // namespace

namespace {
std::size_t pixel_index(const Image& image, int x, int y) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height ||
      image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
    contract_violation("Image pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") outside " +
                       std::to_string(image.width) + "x" + std::to_string(image.height));
  return (std::size_t(y) * std::size_t(image.width) + std::size_t(x)) * 4;
}
}  // namespace

glm::vec4 Image::pixel(int x, int y) const {
  const float* p = &rgba[pixel_index(*this, x, y)];
  return {p[0], p[1], p[2], p[3]};
}

void Image::set_pixel(int x, int y, glm::vec4 v) {
  float* p = &rgba[pixel_index(*this, x, y)];
  p[0] = v.r;
  p[1] = v.g;
  p[2] = v.b;
  p[3] = v.a;
}

bool Image::all_finite() const {
  return std::all_of(rgba.begin(), rgba.end(), [](float v) { return std::isfinite(v); });
}

Image box_filtered(const Image& image, int n) {
  assert(n >= 1 && image.width % n == 0 && image.height % n == 0);
  if (n <= 1) return image;
  Image out(image.width / n, image.height / n);
  const double weight = 1.0 / double(n * n);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      glm::dvec4 sum(0.0);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) sum += glm::dvec4(image.pixel(x * n + i, y * n + j));
      out.set_pixel(x, y, glm::vec4(sum * weight));
    }
  return out;
}

ImageError compare_images(const Image& test, const Image& reference) {
  // Sizes must match (a programmer error otherwise); release builds report an infinite error.
  assert(test.width == reference.width && test.height == reference.height &&
         test.rgba.size() == reference.rgba.size());
  ImageError e;
  if (test.width != reference.width || test.height != reference.height ||
      test.rgba.size() != reference.rgba.size()) {
    const double inf = std::numeric_limits<double>::infinity();
    e.rmse = e.relative_rmse = inf;
    e.psnr_db = 0.0;
    for (double& m : e.max_abs) m = inf;
    return e;
  }
  const std::size_t n = reference.rgba.size();
  if (n == 0) {
    e.psnr_db = kMaxPsnrDb;
    return e;
  }
  double sum_sq_err = 0.0, sum_sq_ref = 0.0, peak = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = reference.rgba[i], t = test.rgba[i];
    // A NaN or infinity in either image is an infinite error, not a silently ignored one.
    double d = t - r;
    if (!std::isfinite(d)) d = std::numeric_limits<double>::infinity();
    sum_sq_err += d * d;
    sum_sq_ref += r * r;
    peak = std::max(peak, r);
    e.max_abs[i % 4] = std::max(e.max_abs[i % 4], std::abs(d));
  }
  e.rmse = std::sqrt(sum_sq_err / double(n));
  const double rms_ref = std::sqrt(sum_sq_ref / double(n));
  e.relative_rmse = rms_ref > 0.0 ? e.rmse / rms_ref : e.rmse;
  e.psnr_db = e.rmse > 0.0 ? std::clamp(20.0 * std::log10(peak / e.rmse), -kMaxPsnrDb, kMaxPsnrDb)
                           : kMaxPsnrDb;
  return e;
}

}  // namespace vkvol
