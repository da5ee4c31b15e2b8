// Rendering from a VolumeView over the application's memory: every element type renders what a
// float volume of the same values renders, and strided views render what the packed array does.
#include <gtest/gtest.h>

#include <glm/gtc/packing.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/volume_view.h"

namespace vkvol {
namespace {

using test::GpuTest;

class VolumeViews : public GpuTest {
 protected:
  static constexpr int kN = 24;
  void SetUp() override {
    GpuTest::SetUp();
    settings_.width = settings_.height = 48;
    settings_.slices = 48;
    settings_.precision = Precision::Float32;
    blobs_ = test::smooth_blobs(kN);
    camera_ = Camera::fit(blobs_.bounds(), {0.3, -0.4, -1.0}, Projection::Perspective, 1.0);
  }
  Image render(const VolumeView& view, const TransferFunction& tf) {
    const auto set = engine().set_volume(view);
    EXPECT_TRUE(set.ok()) << set.error().message;
    auto image = engine().render(tf, camera_, settings_);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(1, 1);
  }
  // The blobs as integers 0..scale (offset by `shift`), stored as T.
  template <class T>
  std::vector<T> quantised(double scale, double shift) const {
    std::vector<T> out;
    for (int k = 0; k < kN; ++k)
      for (int j = 0; j < kN; ++j)
        for (int i = 0; i < kN; ++i) out.push_back(T(std::round(blobs_.value(i, j, k) * scale) + shift));
    return out;
  }
  VolumeView view_of(const void* data, ElementType type) const {
    VolumeView v;
    v.data = data;
    v.type = type;
    v.dims = glm::ivec3(kN);
    v.spacing = blobs_.spacing();
    v.origin = blobs_.origin();
    return v;
  }
  // The same values as a float32 Volume: what every type must render like.
  Image render_as_float(const std::vector<double>& values, const TransferFunction& tf) {
    Volume f = Volume::create(glm::ivec3(kN), VoxelType::Float32, blobs_.spacing(), blobs_.origin()).value();
    auto* p = reinterpret_cast<float*>(f.data());
    for (std::size_t n = 0; n < values.size(); ++n) p[n] = float(values[n]);
    f.update_range();
    return render(f, tf);
  }
  RenderSettings settings_;
  Volume blobs_;
  Camera camera_;
};

TEST_F(VolumeViews, EveryElementTypeRendersLikeFloatsOfTheSameValues) {
  // Data-range transfer function (normalized), so every type maps the same values alike.
  const TransferFunction tf = test::ramp_tf(0.6, 0.1);
  auto compare = [&](const VolumeView& view, const std::vector<double>& values, const char* name) {
    const Image expected = render_as_float(values, tf);
    const Image got = render(view, tf);
    const ImageError e = compare_images(got, expected);
    std::printf("%-8s vs float32 of the same values: relative RMSE %.2e\n", name, e.relative_rmse);
    // Unorm textures are filtered in a different precision than float ones; the values are equal.
    EXPECT_LT(e.relative_rmse, 2e-3) << name;
    EXPECT_GT(expected.pixel(24, 24).a, 0.1f) << "the blobs are visible";
  };
  auto as_doubles = [](const auto& v) { return std::vector<double>(v.begin(), v.end()); };
  const auto i8 = quantised<std::int8_t>(200.0, -100.0);
  compare(view_of(i8.data(), ElementType::Int8), as_doubles(i8), "int8");
  const auto u8 = quantised<std::uint8_t>(255.0, 0.0);
  compare(view_of(u8.data(), ElementType::UInt8), as_doubles(u8), "uint8");
  const auto i16 = quantised<std::int16_t>(60000.0, -30000.0);
  compare(view_of(i16.data(), ElementType::Int16), as_doubles(i16), "int16");
  const auto u16 = quantised<std::uint16_t>(65535.0, 0.0);
  compare(view_of(u16.data(), ElementType::UInt16), as_doubles(u16), "uint16");
  // Beyond 2^24: the texture holds the nearest float, as the float volume does.
  const auto i32 = quantised<std::int32_t>(4.0e9, -2.0e9);
  compare(view_of(i32.data(), ElementType::Int32), as_doubles(i32), "int32");
  const auto u32 = quantised<std::uint32_t>(4.0e9, 0.0);
  compare(view_of(u32.data(), ElementType::UInt32), as_doubles(u32), "uint32");
  std::vector<std::uint16_t> half;
  std::vector<double> half_values;
  for (double v : as_doubles(quantised<double>(1000.0, 0.0))) {
    half.push_back(glm::packHalf1x16(float(v)));
    half_values.push_back(double(glm::unpackHalf1x16(half.back())));
  }
  compare(view_of(half.data(), ElementType::Float16), half_values, "half");
  const auto f64 = quantised<double>(1.0e6, 0.5);
  compare(view_of(f64.data(), ElementType::Float64), f64, "float64");
}

// The same voxels in another layout are the same texture, so the same image, bit for bit.
TEST_F(VolumeViews, StridedViewsRenderLikeThePackedVolume) {
  const TransferFunction tf = test::ramp_tf(0.6, 0.1);
  const Image packed = render(blobs_, tf);
  // Fortran order (x slowest), as a pyvista or Fortran array holds it.
  std::vector<float> fortran(std::size_t(kN) * kN * kN);
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) fortran[(std::size_t(i) * kN + j) * kN + k] = float(blobs_.value(i, j, k));
  VolumeView transposed = view_of(fortran.data(), ElementType::Float32);
  transposed.strides = {4 * kN * kN, 4 * kN, 4};
  EXPECT_EQ(compare_images(render(transposed, tf), packed).rmse, 0.0);
  // Every other element of an interleaved (value, gradient) array.
  std::vector<float> interleaved;
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) interleaved.insert(interleaved.end(), {float(blobs_.value(i, j, k)), -5.0f});
  VolumeView every_other = view_of(interleaved.data(), ElementType::Float32);
  every_other.strides = {8, 8 * kN, 8 * kN * kN};
  EXPECT_EQ(compare_images(render(every_other, tf), packed).rmse, 0.0);
}

TEST_F(VolumeViews, AnInvalidViewIsRefusedAndTheCurrentVolumeKept) {
  const TransferFunction tf = test::ramp_tf(0.6, 0.1);
  const Image before = render(blobs_, tf);
  std::vector<float> data(8, 1.0f);
  VolumeView bad = view_of(data.data(), ElementType::Float32);
  bad.dims = {2, 2, 0};
  const auto r = engine().set_volume(bad);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("dims"), std::string::npos) << r.error().message;
  auto after = engine().render(tf, camera_, settings_);
  ASSERT_TRUE(after.ok());
  EXPECT_EQ(compare_images(*after, before).rmse, 0.0);
}

}  // namespace
}  // namespace vkvol

namespace vkvol {
namespace {

// Resident and peak resident memory of this process (Linux /proc), in bytes.
std::uint64_t status_bytes(const char* key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind(key, 0) == 0) return std::stoull(line.substr(std::strlen(key))) * 1024;
  return 0;
}

// set_volume from a view over the application's memory holds no second copy of the volume on the
// host: the peak resident memory during the call grows by the texture (which a CPU driver keeps in
// host memory; a GPU keeps it on the device) and one staging slab, not by another volume.
TEST_F(VolumeViews, UploadFromAViewHoldsNoSecondCopy) {
  const glm::ivec3 d{512, 512, 256};
  const std::size_t volume_bytes = std::size_t(d.x) * d.y * d.z * sizeof(std::uint16_t);
  std::vector<std::uint16_t> samples(volume_bytes / sizeof(std::uint16_t));
  for (std::size_t n = 0; n < samples.size(); ++n) samples[n] = std::uint16_t((n * 2654435761u) >> 20);
  VolumeView view;
  view.data = samples.data();
  view.type = ElementType::UInt16;
  view.dims = d;
  view.spacing = glm::dvec3(1.0 / 511.0);

  // Reset the peak to what is resident now (Linux: writing 5 to clear_refs).
  { std::ofstream("/proc/self/clear_refs") << "5"; }
  const std::uint64_t before = status_bytes("VmRSS:"), reset_peak = status_bytes("VmHWM:");
  ASSERT_LE(reset_peak, before + (std::uint64_t(8) << 20)) << "the peak could not be reset";
  const auto set = engine().set_volume(view);
  ASSERT_TRUE(set.ok()) << set.error().message;
  const std::uint64_t growth = status_bytes("VmHWM:") - before;
  const std::uint64_t texture = volume_bytes, staging = std::uint64_t(16) << 20;
  std::printf("set_volume of a %zu MiB uint16 view: peak resident memory grew by %.1f MiB "
              "(texture %zu MiB in host memory on a CPU driver, staging slab %llu MiB)\n",
              volume_bytes >> 20, double(growth) / double(1 << 20), std::size_t(texture >> 20),
              static_cast<unsigned long long>(staging >> 20));
  // A host copy of the volume would add another volume_bytes on top of the texture.
  EXPECT_LT(growth, texture + staging + volume_bytes / 4);

  settings_.slices = 32;
  auto image = engine().render(test::ramp_tf(0.6, 0.1), Camera::fit(view.bounds(), {0, 0, -1}, Projection::Perspective, 1.0),
                               settings_);
  ASSERT_TRUE(image.ok()) << image.error().message;
  EXPECT_GT(image->pixel(24, 24).a, 0.1f);
  EXPECT_TRUE(engine().set_volume(blobs_).ok());  // gives the memory back before the next test
}

}  // namespace
}  // namespace vkvol
