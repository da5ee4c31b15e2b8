// 8-bit sRGB PNG output through libpng. libpng reports errors by longjmp; the setjmp lives in
// a function whose locals are all trivially destructible, so nothing is skipped when it fires.
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

#include "io/image_writers.h"
#include "scene/pixel_encoding.h"

namespace vkvol::io {
namespace {

struct PngErrorState {
  char message[256] = "unknown libpng error";
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  if (state && message) std::snprintf(state->message, sizeof state->message, "%s", message);
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

// Returns false with state->message set on failure.
bool write_rows(std::FILE* file, int width, int height, png_bytep* rows, PngErrorState* state) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, state, on_png_error, on_png_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // sRGB chunk, plus the gAMA/cHRM fallbacks the PNG spec recommends beside it.
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

Result<void> write_png_file(const std::string& path, const std::string& display_path, const Image& image) {
  const std::size_t w = std::size_t(image.width), h = std::size_t(image.height);
  std::vector<png_byte> pixels(w * h * 4);
  for (std::size_t i = 0; i < w * h; ++i) std::memcpy(&pixels[i * 4], encode_srgb8(&image.rgba[i * 4]).data(), 4);
  std::vector<png_bytep> rows(h);
  for (std::size_t y = 0; y < h; ++y) rows[y] = pixels.data() + y * w * 4;

  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) return make_error(ErrorCode::Io, "cannot write " + display_path + ": " + std::strerror(errno));
  PngErrorState state;
  const bool ok = write_rows(file, image.width, image.height, rows.data(), &state);
  const bool flushed = std::fflush(file) == 0 && ::fsync(fileno(file)) == 0;
  const int saved_errno = errno;
  const bool closed = std::fclose(file) == 0;
  if (!ok) return make_error(ErrorCode::Io, "cannot write " + display_path + ": libpng: " + state.message);
  if (!flushed || !closed)
    return make_error(ErrorCode::Io, "cannot write " + display_path + ": " + std::strerror(saved_errno));
  return {};
}

}  // namespace vkvol::io
