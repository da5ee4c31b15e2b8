// VolumeView: what the engine reads from an application's memory, for every element type and
// layout, and the views it refuses.
#include <gtest/gtest.h>

#include <glm/gtc/packing.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "scene/voxel_rows.h"
#include "vkvol/histogram.h"
#include "vkvol/scene.h"
#include "vkvol/volume_io.h"
#include "vkvol/volume_view.h"

namespace vkvol {
namespace {

std::vector<double> row(const VoxelRows& rows, int j, int k) {
  std::vector<double> out(std::size_t(rows.dims().x));
  rows.read(j, k, out.data());
  return out;
}

template <class T>
VolumeView packed(const std::vector<T>& data, ElementType type, glm::ivec3 dims) {
  VolumeView v;
  v.data = data.data();
  v.type = type;
  v.dims = dims;
  return v;
}

TEST(VolumeView, ReadsEveryElementTypeExactly) {
  const glm::ivec3 d{3, 1, 1};
  auto check = [&](const VolumeView& v, std::vector<double> expected) {
    ASSERT_TRUE(v.validate().ok()) << to_string(v.type);
    EXPECT_EQ(row(VoxelRows(v), 0, 0), expected) << to_string(v.type);
  };
  check(packed(std::vector<std::int8_t>{-128, 0, 127}, ElementType::Int8, d), {-128, 0, 127});
  check(packed(std::vector<std::uint8_t>{0, 1, 255}, ElementType::UInt8, d), {0, 1, 255});
  check(packed(std::vector<std::int16_t>{-32768, -1, 32767}, ElementType::Int16, d), {-32768, -1, 32767});
  check(packed(std::vector<std::uint16_t>{0, 40000, 65535}, ElementType::UInt16, d), {0, 40000, 65535});
  check(packed(std::vector<std::int32_t>{-2000000000, 5, 2000000000}, ElementType::Int32, d),
        {-2000000000, 5, 2000000000});
  check(packed(std::vector<std::uint32_t>{0, 7, 4000000000u}, ElementType::UInt32, d), {0, 7, 4000000000.0});
  check(packed(std::vector<std::uint16_t>{glm::packHalf1x16(-2.5f), glm::packHalf1x16(0.0f), glm::packHalf1x16(1024.0f)},
               ElementType::Float16, d),
        {-2.5, 0.0, 1024.0});
  check(packed(std::vector<float>{-1.5f, 0.25f, 3e38f}, ElementType::Float32, d), {-1.5, 0.25, double(3e38f)});
  check(packed(std::vector<double>{-1e30, 0.1, 1e30}, ElementType::Float64, d), {-1e30, 0.1, 1e30});
  // Beyond the float range (the texture's): ±FLT_MAX.
  const double fmax = std::numeric_limits<float>::max();
  check(packed(std::vector<double>{-1e300, 0.1, 1e300}, ElementType::Float64, d), {-fmax, 0.1, fmax});
}

// Strides in bytes, any sign: a transposed view, and one flipped along y, read the same voxels as
// the packed array they describe.
TEST(VolumeView, FollowsStridesAnySign) {
  const glm::ivec3 d{4, 3, 2};
  std::vector<float> packed_data(std::size_t(d.x) * d.y * d.z);
  for (std::size_t n = 0; n < packed_data.size(); ++n) packed_data[n] = float(n);
  const VoxelRows reference(packed(packed_data, ElementType::Float32, d));

  // The same voxels stored z fastest (Fortran order of a[x][y][z]).
  std::vector<float> fortran(packed_data.size());
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) fortran[(std::size_t(i) * d.y + j) * d.z + k] = packed_data[(std::size_t(k) * d.y + j) * d.x + i];
  VolumeView transposed = packed(fortran, ElementType::Float32, d);
  transposed.strides = {4 * d.y * d.z, 4 * d.z, 4};

  // Rows stored bottom-up: data points at voxel (0, 0, 0), which is the last row of each slice.
  std::vector<float> flipped(packed_data.size());
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i)
        flipped[(std::size_t(k) * d.y + (d.y - 1 - j)) * d.x + i] = packed_data[(std::size_t(k) * d.y + j) * d.x + i];
  VolumeView upside_down;
  upside_down.data = flipped.data() + std::size_t(d.y - 1) * d.x;
  upside_down.dims = d;
  upside_down.strides = {4, -4 * d.x, 4 * d.x * d.y};

  for (const VolumeView* v : {&transposed, &upside_down}) {
    const VoxelRows rows(*v);
    for (int k = 0; k < d.z; ++k)
      for (int j = 0; j < d.y; ++j) EXPECT_EQ(row(rows, j, k), row(reference, j, k)) << j << " " << k;
    EXPECT_EQ(rows.range().min, 0.0);
    EXPECT_EQ(rows.range().max, double(packed_data.size() - 1));
  }
}

TEST(VolumeView, NonFiniteValuesBecomeTheFiniteEnds) {
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> data{std::nanf(""), -inf, 2.0f, inf, -3.0f};
  const VoxelRows rows(packed(data, ElementType::Float32, {5, 1, 1}));
  EXPECT_TRUE(rows.had_non_finite());
  EXPECT_EQ(rows.range().min, -3.0);
  EXPECT_EQ(rows.range().max, 2.0);
  EXPECT_EQ(row(rows, 0, 0), (std::vector<double>{-3.0, -3.0, 2.0, 2.0, -3.0}));
  // Nothing finite at all: every voxel reads 0.
  const std::vector<float> none{std::nanf(""), inf};
  EXPECT_EQ(row(VoxelRows(packed(none, ElementType::Float32, {2, 1, 1})), 0, 0), (std::vector<double>{0.0, 0.0}));
}

TEST(VolumeView, ViewOfAVolumeSharesItsMemory) {
  auto volume = Volume::create({2, 2, 2}, VoxelType::Int16, {0.5, 1.0, 2.0}, {1.0, 2.0, 3.0});
  ASSERT_TRUE(volume.ok());
  volume->set_value(1, 1, 1, -7.0);
  const VolumeView view(*volume);
  EXPECT_EQ(view.data, static_cast<const void*>(volume->data()));
  EXPECT_EQ(view.type, ElementType::Int16);
  EXPECT_EQ(view.bounds().max, volume->bounds().max);
  EXPECT_EQ(row(VoxelRows(view), 1, 1)[1], -7.0);
  const auto strides = view.effective_strides();
  EXPECT_EQ(strides[0], 2);
  EXPECT_EQ(strides[1], 4);
  EXPECT_EQ(strides[2], 8);
}

TEST(VolumeView, RefusesViewsNamingTheField) {
  const std::vector<float> data(8, 1.0f);
  auto refused = [](const VolumeView& v, const char* field) {
    const auto r = v.validate();
    ASSERT_FALSE(r.ok()) << field;
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(r.error().message.find(field), std::string::npos) << r.error().message;
  };
  VolumeView v = packed(data, ElementType::Float32, {2, 2, 2});
  ASSERT_TRUE(v.validate().ok());
  refused(VolumeView(Volume{}), "data is null");
  VolumeView bad = v;
  bad.dims.y = 0;
  refused(bad, "dims");
  bad = v;
  bad.spacing.z = -1.0;
  refused(bad, "spacing.z");
  bad = v;
  bad.origin.x = std::nan("");
  refused(bad, "origin.x");
  bad = v;
  bad.type = ElementType(42);
  refused(bad, "type");
  bad = v;
  bad.dims = {1 << 14, 1 << 14, 1 << 14};
  refused(bad, "2^40");
}

TEST(VolumeView, OwnerLivesAsLongAsACopyOfTheView) {
  auto memory = std::make_shared<std::vector<float>>(8, 1.0f);
  std::weak_ptr<std::vector<float>> watch = memory;
  VolumeView copy;
  {
    VolumeView v = packed(*memory, ElementType::Float32, {2, 2, 2});
    v.owner = std::move(memory);
    copy = v;
  }
  EXPECT_FALSE(watch.expired()) << "the copy keeps the owner";
  copy = VolumeView{};
  EXPECT_TRUE(watch.expired()) << "the last copy releases it";
}

// What resolving a scene needs of a volume, from a view of the application's memory (the Python
// binding's path) and from a Volume (the CLI's), must agree: same histogram, same framing, same
// transfer function, so the two render the same pixels.
TEST(VolumeView, ResolvesAScenesDefaultsAsItsVolumeDoes) {
  for (const char* demo : {"demo:cloud?n=24", "demo:shell?n=20"}) {
    const Volume volume = make_demo_volume(demo).value();
    // The same values laid out z-flipped in memory the application owns.
    const glm::ivec3 d = volume.dims();
    std::vector<float> flipped(volume.voxel_count());
    const auto* src = reinterpret_cast<const float*>(volume.data());
    const std::size_t plane = std::size_t(d.x) * std::size_t(d.y);
    for (int k = 0; k < d.z; ++k)
      std::memcpy(&flipped[std::size_t(d.z - 1 - k) * plane], src + std::size_t(k) * plane, plane * sizeof(float));
    VolumeView view;
    view.data = &flipped[std::size_t(d.z - 1) * plane];
    view.dims = d;
    view.strides = {4, 4 * d.x, -4 * std::int64_t(plane)};
    view.spacing = volume.spacing();
    view.origin = volume.origin();

    const Histogram a = Histogram::of(volume), b = Histogram::of(view);
    EXPECT_EQ(a.counts(), b.counts()) << demo;
    EXPECT_EQ(a.value_min(), b.value_min());
    EXPECT_EQ(a.value_max(), b.value_max());
    EXPECT_EQ(a.integer_valued(), b.integer_valued());

    Scene scene;
    scene.camera.direction = glm::dvec3(0.3, -0.4, -1.0);
    const ResolvedScene from_volume = resolve_scene(scene, volume).value();
    const ResolvedScene from_view = resolve_scene(scene, view, b).value();
    EXPECT_EQ(from_volume.tf, from_view.tf) << demo;
    EXPECT_EQ(from_volume.tf_source, from_view.tf_source);
    EXPECT_EQ(from_volume.camera, from_view.camera);
    scene.preset = "density";
    scene.window_level = glm::dvec2(0.5, 0.4);
    EXPECT_EQ(resolve_scene(scene, volume).value().tf, resolve_scene(scene, view, b).value().tf);
  }
}

TEST(VolumeView, HistogramAndFramingTakeNonFiniteValuesAsTheTextureDoes) {
  // A visible cube in a NaN fog: NaN renders as the smallest value (transparent), so the framing
  // is the cube's, and the histogram counts the NaNs at the minimum.
  const glm::ivec3 d(12, 10, 8);
  std::vector<float> v(std::size_t(d.x * d.y * d.z), std::numeric_limits<float>::quiet_NaN());
  for (int k = 2; k < 5; ++k)
    for (int j = 3; j < 6; ++j)
      for (int i = 4; i < 7; ++i) v[std::size_t((k * d.y + j) * d.x + i)] = 1.0f;
  v[0] = 0.0f;
  VolumeView view;
  view.data = v.data();
  view.dims = d;
  const Histogram h = Histogram::of(view);
  EXPECT_EQ(h.total(), v.size());
  EXPECT_EQ(h.value_min(), 0.0);
  EXPECT_EQ(h.value_max(), 1.0);
  TransferFunction tf;
  tf.normalized = true;
  tf.points = {{0.0, glm::dvec3(1.0), 0.0}, {0.5, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(1.0), 0.5}};
  const Box framed = visible_bounds(view, tf);
  EXPECT_EQ(framed.min, glm::dvec3(3.0, 2.0, 1.0));
  EXPECT_EQ(framed.max, glm::dvec3(7.0, 6.0, 5.0));
}

// The float copy holds exactly what the texture reads (VoxelRows), with the view's geometry.
TEST(VolumeView, FloatCopyHoldsTheTexturesValues) {
  const glm::ivec3 d(3, 2, 2);
  std::vector<double> v = {1.5, -2.0, 1e300, std::nan(""), 4.0, 5.0, -INFINITY, 7.25, 8.0, INFINITY, 10.0, 11.0};
  VolumeView view;
  view.data = v.data();
  view.type = ElementType::Float64;
  view.dims = d;
  view.spacing = {0.5, 1.0, 2.0};
  view.origin = {1.0, 2.0, 3.0};
  view.anatomy = AnatomicalFrame::ras();
  const Volume copy = to_float_volume(view).value();
  ASSERT_EQ(copy.type(), VoxelType::Float32);
  EXPECT_EQ(copy.dims(), d);
  EXPECT_EQ(copy.spacing(), view.spacing);
  EXPECT_EQ(copy.origin(), view.origin);
  EXPECT_EQ(copy.anatomy, view.anatomy);
  const VoxelRows rows(view);
  std::vector<double> row(3);
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j) {
      rows.read(j, k, row.data());
      for (int i = 0; i < d.x; ++i) EXPECT_EQ(copy.value(i, j, k), double(float(row[std::size_t(i)]))) << i << j << k;
    }
  EXPECT_EQ(copy.value_max(), double(std::numeric_limits<float>::max()));
  EXPECT_FALSE(to_float_volume(VolumeView{}).ok());
}

}  // namespace
}  // namespace vkvol
