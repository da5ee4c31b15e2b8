// Image output: EXR round trips, PNG bytes against the sRGB formula, and failures that leave
// nothing behind.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "test_support.h"
#include "vkvol/image.h"

namespace vkvol {
namespace {

using test::TempDir;

Image gradient_image(int w, int h) {
  Image image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float a = 0.25f + 0.75f * float(x) / float(w - 1);
      image.set_pixel(x, y, {0.1f * float(x) * a, 0.05f * float(y) * a, 0.3f * a, a});
    }
  return image;
}

std::size_t entries_in(const std::filesystem::path& dir) {
  return std::size_t(std::distance(std::filesystem::directory_iterator(dir), {}));
}

TEST(ImageIo, ExrFloatRoundTripIsExact) {
  TempDir dir;
  const Image image = gradient_image(7, 5);
  ASSERT_TRUE(write_image(dir.file("f.exr"), image, ExrPixelType::Float).ok());
  auto back = read_exr(dir.file("f.exr"));
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->width, 7);
  ASSERT_EQ(back->height, 5);
  for (std::size_t i = 0; i < image.rgba.size(); ++i) ASSERT_EQ(back->rgba[i], image.rgba[i]) << i;
  EXPECT_EQ(entries_in(dir.path()), 1u);  // no temporary left over
}

TEST(ImageIo, ExrHalfRoundTripWithinHalfPrecision) {
  TempDir dir;
  Image image = gradient_image(6, 4);
  image.set_pixel(0, 0, {1e6f, 0.0f, -2.0f, 1.0f});  // beyond half range: clamped, never Inf
  ASSERT_TRUE(write_image(dir.file("h.exr"), image, ExrPixelType::Half).ok());
  auto back = read_exr(dir.file("h.exr"));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->pixel(0, 0).r, 65504.0f);
  EXPECT_EQ(back->pixel(0, 0).b, -2.0f);
  for (std::size_t i = 4; i < image.rgba.size(); ++i)
    ASSERT_NEAR(back->rgba[i], image.rgba[i], double(std::fabs(image.rgba[i])) * 1e-3 + 1e-6) << i;
  EXPECT_EQ(back->pixel(5, 3).a, 1.0f);
}

double srgb(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055; }

TEST(ImageIo, PngIsSrgbWithStraightAlpha) {
  TempDir dir;
  Image image(4, 2);
  image.set_pixel(0, 0, {0.0f, 0.002f, 1.0f, 1.0f});  // linear segment and the top
  image.set_pixel(1, 0, {0.18f, 0.5f, 0.8f, 1.0f});
  image.set_pixel(2, 0, {0.09f, 0.25f, 0.5f, 0.5f});  // premultiplied: straight is 0.18, 0.5, 1.0
  image.set_pixel(3, 0, {2.0f, -1.0f, 0.5f, 1.0f});   // clamped
  image.set_pixel(0, 1, {0.3f, 0.3f, 0.3f, 0.0f});    // transparent: no colour
  const std::string path = dir.file("p.png");
  ASSERT_TRUE(write_image(path, image).ok());

  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&png, path.c_str())) << png.message;
  ASSERT_EQ(png.width, 4u);
  ASSERT_EQ(png.height, 2u);
  png.format = PNG_FORMAT_RGBA;
  std::vector<unsigned char> px(PNG_IMAGE_SIZE(png));
  ASSERT_TRUE(png_image_finish_read(&png, nullptr, px.data(), 0, nullptr)) << png.message;
  auto byte = [](double v) { return int(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  auto at = [&](int x, int y, int c) { return int(px[std::size_t((y * 4 + x) * 4 + c)]); };
  EXPECT_EQ(at(0, 0, 0), 0);
  EXPECT_EQ(at(0, 0, 1), byte(12.92 * 0.002));
  EXPECT_EQ(at(0, 0, 2), 255);
  EXPECT_EQ(at(1, 0, 0), byte(srgb(0.18)));
  EXPECT_EQ(at(1, 0, 0), 118);  // the exact curve; a 2.2 power would give 117
  EXPECT_EQ(at(1, 0, 1), byte(srgb(0.5)));
  EXPECT_EQ(at(2, 0, 0), byte(srgb(0.18)));
  EXPECT_EQ(at(2, 0, 1), byte(srgb(0.5)));
  EXPECT_EQ(at(2, 0, 2), 255);
  EXPECT_EQ(at(2, 0, 3), 128);
  EXPECT_EQ(at(3, 0, 0), 255);
  EXPECT_EQ(at(3, 0, 1), 0);
  EXPECT_EQ(at(0, 1, 0), 0);
  EXPECT_EQ(at(0, 1, 3), 0);

  // The sRGB chunk is present.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  png_structp rd = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(rd);
  png_init_io(rd, f);
  png_read_info(rd, info);
  int intent = -1;
  EXPECT_TRUE(png_get_sRGB(rd, info, &intent));
  png_destroy_read_struct(&rd, &info, nullptr);
  std::fclose(f);
}

TEST(ImageIo, UnwritableDestinationFailsAndLeavesNothing) {
  TempDir dir;
  const Image image = gradient_image(3, 3);
  for (const char* ext : {".png", ".exr"}) {
    auto missing = write_image(dir.file("no/such/dir/out") + ext, image);
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().code, ErrorCode::Io);
    EXPECT_NE(missing.error().message.find(dir.file("no/such/dir/out")), std::string::npos) << missing.error().message;

    std::ofstream(dir.file("plain")) << "x";
    auto under_file = write_image(dir.file("plain/out") + std::string(ext), image);
    ASSERT_FALSE(under_file.ok());
    EXPECT_EQ(under_file.error().code, ErrorCode::Io);
    EXPECT_EQ(entries_in(dir.path()), 1u);  // only "plain": no output, no temporary

    // Renaming over a directory fails after the data is written; the temporary must go.
    std::filesystem::create_directory(dir.file(std::string("taken") + ext));
    auto over_dir = write_image(dir.file(std::string("taken") + ext), image);
    EXPECT_FALSE(over_dir.ok());
    EXPECT_EQ(entries_in(dir.path()), 2u);
    std::filesystem::remove(dir.file(std::string("taken") + ext));
  }
}

TEST(ImageIo, NonFiniteOrMalformedImagesAreRefused) {
  TempDir dir;
  Image image = gradient_image(3, 3);
  image.set_pixel(1, 2, {std::nanf(""), 0, 0, 1});
  for (const char* name : {"nan.png", "nan.exr"}) {
    auto r = write_image(dir.file(name), image);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Internal);
    EXPECT_NE(r.error().message.find("(1, 2)"), std::string::npos) << r.error().message;
  }
  Image inf = gradient_image(2, 2);
  inf.rgba[3] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(write_image(dir.file("inf.exr"), inf).ok());
  Image empty;
  EXPECT_EQ(write_image(dir.file("empty.png"), empty).error().code, ErrorCode::Internal);
  Image short_rgba = gradient_image(2, 2);
  short_rgba.rgba.pop_back();
  EXPECT_EQ(write_image(dir.file("short.exr"), short_rgba).error().code, ErrorCode::Internal);
  EXPECT_EQ(entries_in(dir.path()), 0u);
}

TEST(ImageIo, UnknownExtensionAndUnreadableExr) {
  TempDir dir;
  auto r = write_image(dir.file("out.tga"), gradient_image(2, 2));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(r.error().message.find(".exr"), std::string::npos);
  EXPECT_EQ(entries_in(dir.path()), 0u);

  std::ofstream(dir.file("bad.exr")) << "not an exr file at all";
  auto bad = read_exr(dir.file("bad.exr"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("bad.exr"), std::string::npos);
  EXPECT_FALSE(read_exr(dir.file("missing.exr")).ok());
}

}  // namespace
}  // namespace vkvol
