// Axis-aligned slicing: agreement with view-aligned slicing on voxel planes, the stack switch
// seen in frame-to-frame differences, and its error against the CPU reference over angle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/reference.h"

namespace vkvol {
namespace {

using test::GpuTest;

constexpr double kPi = 3.14159265358979323846;

glm::dvec3 about_y(double deg) {  // 0°: looking down −z (z stack); 90°: looking along +x
  const double r = deg * kPi / 180.0;
  return {std::sin(r), 0.0, -std::cos(r)};
}

// The ramp, transparent below 8% so the blobs' faint tails on the box faces add nothing: the
// face planes are slices of axis-aligned slicing but not of view-aligned slicing with a sample
// distance (its planes lie strictly inside the box).
TransferFunction clear_edge_tf() {
  TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = 0.05;
  tf.points = {{0.0, {0.2, 0.3, 0.9}, 0.0},
               {0.08, {0.2, 0.3, 0.9}, 0.0},
               {0.4, {0.9, 0.5, 0.2}, 0.15},
               {1.0, {1.0, 1.0, 0.9}, 0.3}};
  return tf;
}

class AxisAligned : public GpuTest {
 protected:
  Image render(const TransferFunction& tf, const Camera& camera, const RenderSettings& settings,
               RenderStats* stats = nullptr) {
    auto image = engine().render(tf, camera, settings, stats);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(settings.width, settings.height);
  }
  void upload(const Volume& volume) {
    auto uploaded = engine().set_volume(volume);
    ASSERT_TRUE(uploaded.ok()) << uploaded.error().message;
  }
  static RenderSettings small(Technique technique) {
    RenderSettings s;
    s.technique = technique;
    s.width = s.height = 48;
    s.precision = Precision::Float32;
    s.background = {0, 0, 0, 0};
    return s;
  }
};

// Seen along each axis with orthographic rays, both techniques sample the same voxel planes with
// the same path length (view-aligned: a sample distance of one voxel from an eye a whole number
// of voxels away), and bilinear in a layer equals trilinear on its plane. Every stack is checked,
// so a wrong transposition fails. Bound: relative RMSE < 1e-5 (measured ≈ 7e-8: float rounding of
// texture coordinates only).
TEST_F(AxisAligned, AlongAnAxisMatchesViewAlignedOnVoxelPlanes) {
  const Volume volume = test::smooth_blobs(33);  // spacing 1/16 over [-1, 1]^3
  upload(volume);
  const TransferFunction tf = clear_edge_tf();
  const struct { glm::dvec3 position, up; } views[] = {
      {{0, 0, 4}, {0, 1, 0}}, {{-4, 0, 0}, {0, 1, 0}}, {{0, 4, 0}, {0, 0, -1}}, {{0, 0, -4}, {1, 0, 0}}};
  for (const auto& v : views) {
    Camera camera;
    camera.projection = Projection::Orthographic;
    camera.position = v.position;
    camera.target = {0, 0, 0};
    camera.up = v.up;
    camera.ortho_height = 2.5;
    RenderSettings view = small(Technique::ViewAligned);
    view.sample_distance_world = 1.0 / 16.0;
    RenderSettings axis = small(Technique::AxisAligned);
    axis.slices = 256;  // every plane
    RenderStats stats;
    const Image a = render(tf, camera, axis, &stats);
    EXPECT_EQ(stats.slices, 33);
    const Image b = render(tf, camera, view, &stats);
    EXPECT_EQ(stats.slices, 31) << "view-aligned planes exclude the two faces";
    ASSERT_GT(b.pixel(24, 24).a, 0.2f) << "the view must see the blobs";
    const double err = compare_images(a, b).relative_rmse;
    std::printf("view from (%g, %g, %g): axis vs view relative RMSE %.3e\n", v.position.x, v.position.y,
                v.position.z, err);
    EXPECT_LT(err, 1e-5);
  }
}

// The stacks belong to the volume: after set_volume the next render uses the new data.
TEST_F(AxisAligned, StacksAreRebuiltForANewVolume) {
  const TransferFunction tf = clear_edge_tf();
  Camera camera;
  camera.projection = Projection::Orthographic;
  camera.position = {4, 0, 0};
  camera.ortho_height = 2.5;
  RenderSettings view = small(Technique::ViewAligned);
  view.sample_distance_world = 1.0 / 16.0;
  const RenderSettings axis = small(Technique::AxisAligned);
  upload(test::smooth_blobs(33));
  (void)render(tf, camera, axis);
  Volume other = test::smooth_blobs(33);
  for (int k = 0; k < 33; ++k)  // mirror in y so the image changes
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 33; ++i) {
        const double lo = other.value(i, j, k), hi = other.value(i, 32 - j, k);
        other.set_value(i, j, k, hi);
        other.set_value(i, 32 - j, k, lo);
      }
  other.update_range();
  upload(other);
  EXPECT_LT(compare_images(render(tf, camera, axis), render(tf, camera, view)).relative_rmse, 1e-5);
}

// The stacks cost three times the volume texture, and only once axis-aligned renders.
TEST_F(AxisAligned, StacksTakeThreeTimesTheVolume) {
  const Volume volume = test::smooth_blobs(24, VoxelType::UInt16);
  upload(volume);
  const Camera camera = Camera::fit(volume.bounds(), {0.2, 0.1, -1}, Projection::Perspective, 1.0);
  RenderStats view_stats, axis_stats;
  (void)render(test::ramp_tf(), camera, small(Technique::ViewAligned), &view_stats);
  (void)render(test::ramp_tf(), camera, small(Technique::AxisAligned), &axis_stats);
  const std::uint64_t stacks = 3ull * volume.size_bytes();
  const std::uint64_t grown = axis_stats.device_bytes - view_stats.device_bytes;
  EXPECT_GE(grown, stacks);
  EXPECT_LT(grown, stacks + (1u << 20)) << "stacks plus the technique's small buffers";
}

// Sweeping about y in 0.1° steps across 45°, the stack switches from z to x between 44.9° and 45°.
// Frame-to-frame relative RMSE there jumps for axis-aligned (the sampled planes change from one
// frame to the next) but not for view-aligned (its planes turn with the camera). At 16 slices of a
// 32³ volume (measured on lavapipe: ratio ≈ 11 and ≈ 1.0) the bounds are: axis-aligned switch step
// > 5× the largest other step; view-aligned < 1.5×.
TEST_F(AxisAligned, SwitchShowsInFrameToFrameDifference) {
  const Volume volume = test::smooth_blobs(32);
  upload(volume);
  const TransferFunction tf = test::ramp_tf(0.3, 0.05);
  const double angles[] = {44.7, 44.8, 44.9, 45.0, 45.1, 45.2};
  constexpr int kSwitch = 3;  // the step from angles[2] to angles[3] (45° is a tie: x)
  for (Technique technique : {Technique::AxisAligned, Technique::ViewAligned}) {
    RenderSettings settings = small(technique);
    settings.slices = 16;  // every other plane of 32
    Image previous;
    double switch_step = 0.0, other_max = 0.0;
    for (int f = 0; f < 6; ++f) {
      const Camera camera = Camera::fit(volume.bounds(), about_y(angles[f]), Projection::Perspective, 1.0);
      Image image = render(tf, camera, settings);
      if (f > 0) {
        const double d = compare_images(image, previous).relative_rmse;
        std::printf("%s %.1f° → %.1f°: frame difference %.3e\n", to_string(technique), angles[f - 1], angles[f], d);
        if (f == kSwitch) switch_step = d;
        else other_max = std::max(other_max, d);
      }
      previous = std::move(image);
    }
    ASSERT_GT(other_max, 0.0);
    const double ratio = switch_step / other_max;
    std::printf("%s: switch step / largest other step = %.2f\n", to_string(technique), ratio);
    if (technique == Technique::AxisAligned)
      EXPECT_GT(ratio, 5.0);
    else
      EXPECT_LT(ratio, 1.5);
  }
}

// Against the reference, axis-aligned error grows as the view turns away from the stack axis
// (planes seen obliquely, coarser sampling along the ray) and peaks at 45°, where the stack
// switches. 16 slices of a 32³ volume (every other plane), perspective, reference step 0.004
// (measured on lavapipe: 8.6e-3 at 0°, 1.7e-2 at 44.9°). Bounds: relative RMSE < 1.2e-2 at 0°;
// at 44.9° more than 1.5× the error at 0°, 22.5°, 67.5° and 90°.
TEST_F(AxisAligned, ReferenceErrorPeaksAt45Degrees) {
  const Volume volume = test::smooth_blobs(32);
  upload(volume);
  const TransferFunction tf = test::ramp_tf(0.3, 0.05);
  RenderSettings settings = small(Technique::AxisAligned);
  settings.slices = 16;  // every other plane of 32
  ReferenceOptions ref_options;
  ref_options.step_world = 0.004;
  const double angles[] = {0.0, 22.5, 44.9, 67.5, 90.0};
  double err[5];
  for (int i = 0; i < 5; ++i) {
    const Camera camera = Camera::fit(volume.bounds(), about_y(angles[i]), Projection::Perspective, 1.0);
    auto ref = render_reference(volume, tf, camera, settings, ref_options);
    ASSERT_TRUE(ref.ok()) << ref.error().message;
    err[i] = compare_images(render(tf, camera, settings), *ref).relative_rmse;
    std::printf("%5.1f°: axis-aligned vs reference relative RMSE %.3e\n", angles[i], err[i]);
  }
  EXPECT_LT(err[0], 1.2e-2);
  for (int i : {0, 1, 3, 4}) EXPECT_GT(err[2], 1.5 * err[i]) << angles[i] << "°";
}

}  // namespace
}  // namespace vkvol
