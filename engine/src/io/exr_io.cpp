// OpenEXR output (half via RgbaOutputFile, float via OutputFile) and input. OpenEXR reports
// failures with exceptions; every one is caught here.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <half.h>

#include <algorithm>
#include <exception>
#include <limits>
#include <vector>

#include "io/image_writers.h"

namespace vkvol {
namespace io {

Result<void> write_exr_file(const std::string& path, const std::string& display_path, const Image& image,
                            ExrPixelType type) {
  const int w = image.width, h = image.height;
  try {
    if (type == ExrPixelType::Half) {
      // Finite floats beyond the half range are clamped: an Inf must not appear in the file.
      static constexpr float kMaxHalf = 65504.0f;
      std::vector<Imf::Rgba> pixels(std::size_t(w) * std::size_t(h));
      for (std::size_t i = 0; i < pixels.size(); ++i) {
        const float* p = &image.rgba[i * 4];
        auto c = [](float v) { return half(std::clamp(v, -kMaxHalf, kMaxHalf)); };
        pixels[i] = Imf::Rgba(c(p[0]), c(p[1]), c(p[2]), c(p[3]));
      }
      Imf::RgbaOutputFile file(path.c_str(), w, h, Imf::WRITE_RGBA);
      file.setFrameBuffer(pixels.data(), 1, std::size_t(w));
      file.writePixels(h);
    } else {
      Imf::Header header(w, h);
      const char* names[4] = {"R", "G", "B", "A"};
      Imf::FrameBuffer frame;
      char* base = reinterpret_cast<char*>(const_cast<float*>(image.rgba.data()));
      for (int c = 0; c < 4; ++c) {
        header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
        frame.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), 4 * sizeof(float),
                                          4 * sizeof(float) * std::size_t(w)));
      }
      Imf::OutputFile file(path.c_str(), header);
      file.setFrameBuffer(frame);
      file.writePixels(h);
    }
  } catch (const std::exception& e) {
    return make_error(ErrorCode::Io, "cannot write " + display_path + ": " + e.what());
  } catch (...) {
    return make_error(ErrorCode::Io, "cannot write " + display_path + ": unknown OpenEXR failure");
  }
  return {};
}

}  // namespace io

Result<Image> read_exr(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const long long w = (long long)dw.max.x - dw.min.x + 1, h = (long long)dw.max.y - dw.min.y + 1;
    if (w <= 0 || h <= 0 || w * h > (1ll << 28))
      return make_error(ErrorCode::Parse, path + ": unsupported data window " + std::to_string(w) + "x" +
                                              std::to_string(h));
    const Imf::ChannelList& channels = file.header().channels();
    const bool rgb = channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B");
    const bool luminance = channels.findChannel("Y") != nullptr;
    if (!rgb && !luminance) return make_error(ErrorCode::Parse, path + ": no R,G,B or Y channels");

    Image image(static_cast<int>(w), static_cast<int>(h));
    const std::size_t xs = 4 * sizeof(float), ys = xs * std::size_t(w);
    // OpenEXR addresses the buffer by absolute pixel coordinates; shift the base so the data
    // window's corner lands on element 0.
    char* base = reinterpret_cast<char*>(image.rgba.data()) - std::ptrdiff_t(dw.min.x) * std::ptrdiff_t(xs) -
                 std::ptrdiff_t(dw.min.y) * std::ptrdiff_t(ys);
    Imf::FrameBuffer frame;
    if (rgb) {
      frame.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys));
      frame.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xs, ys));
      frame.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys));
    } else {
      frame.insert("Y", Imf::Slice(Imf::FLOAT, base, xs, ys));
    }
    // A missing alpha channel reads as opaque.
    frame.insert("A", Imf::Slice(Imf::FLOAT, base + 3 * sizeof(float), xs, ys, 1, 1, 1.0));
    file.setFrameBuffer(frame);
    file.readPixels(dw.min.y, dw.max.y);
    if (!rgb)
      for (std::size_t i = 0; i < image.rgba.size(); i += 4) image.rgba[i + 1] = image.rgba[i + 2] = image.rgba[i];
    return image;
  } catch (const std::exception& e) {
    return make_error(ErrorCode::Io, "cannot read " + path + ": " + e.what());
  } catch (...) {
    return make_error(ErrorCode::Io, "cannot read " + path + ": unknown OpenEXR failure");
  }
}

}  // namespace vkvol
