// Hostile data: degenerate dims, huge flat volumes, anisotropy, constant and empty data, NaN/Inf
// voxels, the full 16-bit ranges and axes flipped by a file's direction matrix.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "io/loader_common.h"
#include "stability_support.h"
#include "vkvol/volume_io.h"

namespace vkvol::stability {
namespace {

// One voxel: a box of zero size. Camera fitting stays finite and both renderers give the
// background.
TEST_F(StabilityTest, SingleVoxelVolume) {
  Volume v = Volume::create({1, 1, 1}, VoxelType::Float32).value();
  v.set_value(0, 0, 0, 1.0);
  v.update_range();
  const Camera camera = Camera::fit(v.bounds(), {0.3, -0.2, -1}, Projection::Perspective, 1.0);
  ASSERT_TRUE(std::isfinite(camera.position.x + camera.position.y + camera.position.z));
  RenderSettings settings = small_settings(16, 64);
  settings.background = {0.1, 0.2, 0.3, 1.0};
  const Image image = gpu(v, uniform_tf(0.9, 1.0), camera, settings);
  expect_sane(image, "1x1x1");
  EXPECT_FLOAT_EQ(image.pixel(8, 8).r, 0.1f);
  EXPECT_FLOAT_EQ(image.pixel(8, 8).a, 1.0f);
}

// 1×N×N and N×N×1 have zero thickness: background from any side (see also the geometry case).
TEST_F(StabilityTest, OneByNByNVolume) {
  for (glm::ivec3 dims : {glm::ivec3(1, 32, 32), glm::ivec3(32, 32, 1)}) {
    const Volume v = test::constant_volume(dims, 1.0, glm::dvec3(0.1));
    for (glm::dvec3 dir : {glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, -1), glm::dvec3(1, 1, 1)}) {
      const Camera camera = Camera::fit(v.bounds(), dir, Projection::Orthographic, 1.0);
      const Image image = gpu(v, uniform_tf(0.9, 0.1), camera, small_settings(16, 64));
      expect_sane(image, "flat");
      EXPECT_EQ(max_alpha(image), 0.0f);
    }
  }
}

// 2048×2048×4 uint8 (16 MiB, far from cubic): uploads, renders and matches the reference;
// the measured upload + render time is printed.
TEST_F(StabilityTest, NonCubic2048x2048x4) {
  Volume v = Volume::create({2048, 2048, 4}, VoxelType::UInt8, {1.0 / 2047, 1.0 / 2047, 0.1}).value();
  std::uint8_t* p = reinterpret_cast<std::uint8_t*>(v.data());
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 2048; ++j)
      for (int i = 0; i < 2048; ++i)
        *p++ = std::uint8_t(((i / 256 + j / 256) % 2) * 200 + 40 * k / 3);  // 8×8 checker
  v.update_range();
  const auto start = std::chrono::steady_clock::now();
  const Camera camera = Camera::fit(v.bounds(), {0.2, 0.1, -1}, Projection::Orthographic, 1.0);
  const TransferFunction tf = test::ramp_tf(0.6, 0.05);
  RenderSettings settings = small_settings(32, 128);
  const Image image = gpu(v, tf, camera, settings);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  expect_sane(image, "2048x2048x4");
  const Image ref = reference(v, tf, camera, settings, 0.0025);
  const double err = compare_images(image, ref).relative_rmse;
  VKVOL_MEASURED("2048x2048x4 uint8: upload + render %.0f ms, relative RMSE %.3e (bound 2e-2)\n", ms, err);
  EXPECT_LT(err, 2e-2);
}

// Spacing 1:1:20 (a thick-sliced scan): the box is 20× deeper than its voxel pitch suggests and
// the image still matches the reference.
TEST_F(StabilityTest, AnisotropicSpacing1To1To20) {
  const Volume blobs = test::smooth_blobs(24);
  Volume v = Volume::create({24, 24, 6}, VoxelType::Float32, {0.01, 0.01, 0.2}).value();
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 24; ++i) v.set_value(i, j, k, blobs.value(i, j, k * 4 + 2));
  v.update_range();
  const TransferFunction tf = test::ramp_tf(0.3, 0.02);
  for (glm::dvec3 dir : {glm::dvec3(0, 0, -1), glm::dvec3(1, 0.2, 0.1)}) {
    const Camera camera = Camera::fit(v.bounds(), dir, Projection::Perspective, 1.0);
    RenderSettings settings = small_settings(32, 512);
    const Image image = gpu(v, tf, camera, settings);
    expect_sane(image, "1:1:20");
    const Image ref = reference(v, tf, camera, settings, 0.001);
    const double err = compare_images(image, ref).relative_rmse;
    VKVOL_MEASURED("spacing 1:1:20, view (%g,%g,%g): relative RMSE %.3e (bound 1e-2)\n", dir.x, dir.y, dir.z, err);
    EXPECT_LT(err, 1e-2);
  }
}

// A constant volume (zero-width value range) with a normalised and a data-space transfer
// function: the slab's analytic opacity.
TEST_F(StabilityTest, ConstantVolume) {
  const Volume cube = unit_cube(8, 7.0);
  const Camera camera = ortho_view(cube.bounds(), {0, 0, -1});
  const TransferFunction def = test::normalized_ramp_tf(0.1);
  // A normalised ramp puts constant data mid-range (normalized 0.5): α0 = 0.01 + (0.08 − 0.01)·0.5.
  const Image image = gpu(cube, def, camera, small_settings(16, 128));
  expect_sane(image, "constant, normalised tf");
  const double a0 = 0.01 + (0.08 - 0.01) * (0.5 - 0.35) / (0.65 - 0.35);
  const double exact = correct_opacity(a0, 0.1, 1.0);
  VKVOL_MEASURED("constant volume, normalised tf: centre alpha %.6f, analytic %.6f\n", double(image.pixel(8, 8).a), exact);
  EXPECT_NEAR(image.pixel(8, 8).a, exact, 2e-3);
  TransferFunction data;
  data.reference_length = 0.5;
  data.points = {{7.0, {1, 1, 1}, 0.4}};
  const Image single = gpu(cube, data, camera, small_settings(16, 128));
  EXPECT_NEAR(single.pixel(8, 8).a, correct_opacity(0.4, 0.5, 1.0), 1e-4);
}

// All zero, in every voxel type. A data-space transfer function that is clear at 0 gives the
// background exactly; a normalised one follows the constant-volume rule (a zero-width range sits
// mid-ramp), giving the same uniform slab in every type.
TEST_F(StabilityTest, AllZeroVolume) {
  TransferFunction clear_at_zero;
  clear_at_zero.points = {{0.0, {1, 1, 1}, 0.0}, {1.0, {1, 1, 1}, 0.5}};
  double first_centre = -1.0;
  for (VoxelType type : {VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int16, VoxelType::Float32}) {
    const Volume v = Volume::create({8, 8, 8}, type).value();
    const Camera camera = Camera::fit(v.bounds(), {0, 0, -1}, Projection::Orthographic, 1.0);
    const Image clear = gpu(v, clear_at_zero, camera, small_settings(16, 64));
    expect_sane(clear, to_string(type));
    EXPECT_EQ(max_alpha(clear), 0.0) << to_string(type);
    const Image ramp = gpu(v, test::normalized_ramp_tf(1.0), camera, small_settings(16, 64));
    expect_sane(ramp, to_string(type));
    const double centre = ramp.pixel(8, 8).a;
    if (first_centre < 0.0) first_centre = centre;
    EXPECT_NEAR(centre, first_centre, 1e-6) << to_string(type);
  }
}

// The non-finite rule (docs/MODEL.md): NaN and −Inf become the finite minimum, +Inf the finite
// maximum. Loaders apply it and report it; a volume handed to the engine directly gets the same
// rule at upload, so its image equals that of the sanitised volume, bit for bit.
TEST_F(StabilityTest, NanInfVoxelsFollowTheRule) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  Volume dirty = test::smooth_blobs(16);
  float* p = reinterpret_cast<float*>(dirty.data());
  const std::size_t n = dirty.voxel_count();
  for (std::size_t i = 0; i < n; i += 7) p[i] = nan;
  for (std::size_t i = 3; i < n; i += 11) p[i] = inf;
  for (std::size_t i = 5; i < n; i += 13) p[i] = -inf;
  dirty.update_range();
  Volume clean = dirty;
  const std::size_t replaced = io::replace_non_finite(clean);
  EXPECT_GT(replaced, 0u);
  EXPECT_TRUE(std::isfinite(clean.value_min()) && std::isfinite(clean.value_max()));

  const Camera camera = Camera::fit(dirty.bounds(), {0.3, -0.2, -1}, Projection::Perspective, 1.0);
  const TransferFunction tf = test::ramp_tf(0.3, 0.05);
  const RenderSettings settings = small_settings(24, 128);
  const Image from_dirty = gpu(dirty, tf, camera, settings);
  expect_sane(from_dirty, "NaN/Inf voxels");
  const Image from_clean = gpu(clean, tf, camera, settings);
  EXPECT_EQ(compare_images(from_dirty, from_clean).rmse, 0.0);
  EXPECT_GT(max_alpha(from_dirty), 0.01f);

  // All NaN: no finite voxel, so everything becomes 0 (transparent under the normalised ramp).
  Volume all_nan = test::constant_volume({4, 4, 4}, double(nan));
  const Image empty = gpu(all_nan, test::normalized_ramp_tf(1), camera, settings);
  expect_sane(empty, "all NaN");

  // Through a loader: a float32 raw file with NaN/±Inf is sanitised and the count reported.
  test::TempDir dir;
  const std::string path = dir.file("dirty.raw");
  {
    const float values[8] = {0.5f, nan, inf, -inf, 0.25f, 1.0f, nan, 0.75f};
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(values), sizeof(values));
  }
  LoadOptions load;
  load.raw.dims = {2, 2, 2};
  load.raw.type = "float32";
  auto loaded = load_volume(path, load);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->value_min(), 0.25);
  EXPECT_EQ(loaded->value_max(), 1.0);
  EXPECT_EQ(loaded->value(1, 0, 0), 0.25);  // NaN → min
  EXPECT_EQ(loaded->value(0, 1, 0), 1.0);   // +Inf → max
  EXPECT_EQ(loaded->value(1, 1, 0), 0.25);  // −Inf → min
  EXPECT_NE(loaded->description.find("replaced 4 non-finite voxels"), std::string::npos) << loaded->description;
}

// The extremes of int16 and uint16 reach the texture exactly (int16 through its +32768 offset):
// the image of a volume spanning the whole range matches the reference.
TEST_F(StabilityTest, Full16BitRanges) {
  for (VoxelType type : {VoxelType::Int16, VoxelType::UInt16}) {
    const double lo = type == VoxelType::Int16 ? -32768.0 : 0.0, hi = type == VoxelType::Int16 ? 32767.0 : 65535.0;
    Volume v = Volume::create({16, 16, 16}, type, glm::dvec3(1.0 / 15)).value();
    for (int k = 0; k < 16; ++k)
      for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i) v.set_value(i, j, k, lo + (hi - lo) * double((i * 7 + j * 3 + k) % 16) / 15.0);
    v.update_range();
    ASSERT_EQ(v.value_min(), lo);
    ASSERT_EQ(v.value_max(), hi);
    // A data-space step right at the top: only the maximum value is opaque, so an off-by-one in the
    // value map changes the image.
    TransferFunction tf;
    tf.reference_length = 0.05;
    tf.points = {{lo, {0.2, 0.4, 1.0}, 0.05}, {hi - 1.0, {1.0, 0.5, 0.2}, 0.05}, {hi, {1, 1, 1}, 0.9}};
    const Camera camera = Camera::fit(v.bounds(), {0.2, 0.3, -1}, Projection::Orthographic, 1.0);
    const RenderSettings settings = small_settings(32, 256);
    const Image image = gpu(v, tf, camera, settings);
    expect_sane(image, to_string(type));
    const Image ref = reference(v, tf, camera, settings, 0.002);
    const double err = compare_images(image, ref).relative_rmse;
    VKVOL_MEASURED("full %s range: relative RMSE %.3e (bound 1e-2)\n", to_string(type), err);
    EXPECT_LT(err, 1e-2) << to_string(type);
  }
}

// A NRRD whose direction matrix flips x and z: the loader mirrors the data and keeps the world
// box, so the image equals that of the same field stored unflipped.
TEST_F(StabilityTest, FlippedAxesFromDirectionMatrix) {
  const Volume plain = test::smooth_blobs(12);  // box [-1, 1]^3
  const double h = plain.spacing().x;
  test::TempDir dir;
  const std::string path = dir.file("flipped.nrrd");
  {
    std::ofstream f(path, std::ios::binary);
    f.precision(17);
    f << "NRRD0004\ntype: float\ndimension: 3\nsizes: 12 12 12\nspace: left-posterior-superior\n"
      << "space directions: (" << -h << ",0,0) (0," << h << ",0) (0,0," << -h << ")\n"
      << "space origin: (1,-1,1)\nencoding: raw\nendian: little\n\n";
    // Sample (i, j, k) of the file sits at world (1 − i·h, −1 + j·h, 1 − k·h).
    for (int k = 0; k < 12; ++k)
      for (int j = 0; j < 12; ++j)
        for (int i = 0; i < 12; ++i) {
          const float v = float(plain.value(11 - i, j, 11 - k));
          f.write(reinterpret_cast<const char*>(&v), sizeof v);
        }
  }
  auto loaded = load_volume(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_NEAR(loaded->bounds().min.x, -1.0, 1e-9);
  EXPECT_NEAR(loaded->bounds().max.z, 1.0, 1e-9);
  EXPECT_NE(loaded->description.find("flipped"), std::string::npos) << loaded->description;
  for (int i = 0; i < 12; ++i) EXPECT_EQ(loaded->value(i, 3, 5), double(float(plain.value(i, 3, 5))));

  const Camera camera = Camera::fit(plain.bounds(), {0.3, -0.2, -1}, Projection::Perspective, 1.0);
  const TransferFunction tf = test::ramp_tf(0.3, 0.05);
  const RenderSettings settings = small_settings(24, 128);
  const Image a = gpu(plain, tf, camera, settings);
  const Image b = gpu(*loaded, tf, camera, settings);
  expect_sane(b, "flipped");
  EXPECT_LT(compare_images(b, a).rmse, 1e-7);
}

}  // namespace
}  // namespace vkvol::stability
