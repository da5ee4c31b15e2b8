// What a new user's first command rests on, without a device: the histogram, the default
// transfer function and presets, imported ParaView and Slicer presets, window/level, and the
// default camera of an oriented volume.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "scene/transfer_import.h"
#include "test_support.h"
#include "test_volumes.h"
#include "volume_files.h"
#include "vkvol/presets.h"
#include "vkvol/scene.h"
#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

using test::TempDir;

// n³ voxels: `background` everywhere, and a ball of radius 0.3 (of the box) at `structure`.
Volume ball_in_background(int n, VoxelType type, double background, double structure) {
  Volume v = Volume::create({n, n, n}, type).value();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 p = (glm::dvec3(i, j, k) + 0.5) / double(n) - 0.5;
        v.set_value(i, j, k, glm::length(p) < 0.3 ? structure : background);
      }
  v.update_range();
  return v;
}

TEST(Histogram, PercentilesAndModesOfKnownData) {
  // uint8 0..99 repeated: a uniform distribution, one bin per value.
  Volume v = Volume::create({100, 10, 1}, VoxelType::UInt8).value();
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 100; ++i) v.set_value(i, j, 0, i);
  v.update_range();
  const Histogram& h = v.histogram();
  EXPECT_EQ(h.bins(), 100);
  EXPECT_EQ(h.total(), 1000u);
  EXPECT_NEAR(h.percentile(50.0), 49.5, 0.51);
  EXPECT_EQ(h.percentile(0.0), 0.0);
  EXPECT_EQ(h.percentile(100.0), 99.0);
  EXPECT_NEAR(h.fraction_below(25.0), 0.25, 0.01);
  EXPECT_NEAR(h.mean(), 49.5, 1e-9);

  // A dominant background and a smaller structure: two modes, the background first.
  const Volume b = ball_in_background(32, VoxelType::Float32, 0.0, 5.0);
  const std::vector<HistogramMode> modes = b.histogram().modes();
  ASSERT_GE(modes.size(), 2u);
  EXPECT_NEAR(modes[0].value, 0.0, 0.01);
  EXPECT_GT(modes[0].fraction, 0.8);
  EXPECT_NEAR(modes[1].value, 5.0, 0.01);
}

TEST(Histogram, OutliersDoNotSqueezeTheRest) {
  Volume v = test::smooth_blobs(24);
  float* p = reinterpret_cast<float*>(v.data());
  p[0] = 1e6f;  // one outlier a million times the data's scale
  v.update_range();
  const Histogram& h = v.histogram();
  EXPECT_EQ(h.value_max(), 1e6);
  EXPECT_LT(h.high(), 10.0) << "the bins were narrowed to the central values";
  EXPECT_EQ(h.above(), 1u);
  EXPECT_LT(h.percentile(99.0), 1.01);
}

// The default transfer function leaves the background mode clear and shows what lies above it,
// wherever the background sits in the range.
TEST(DefaultTransfer, BackgroundClearStructureVisible) {
  struct Case {
    const char* name;
    double background, structure, low, high;  // the range is [low, high] through two voxels
  };
  for (const Case& c : {Case{"background at 0 %", 0.0, 60.0, 0.0, 100.0},
                        Case{"background at 25 %", 0.0, 30.0, -25.0, 75.0},
                        Case{"background at 50 %", 0.0, 20.0, -50.0, 50.0},
                        Case{"bulk at 1/10 of an outlier", 1.0, 3.0, 0.0, 11.6}}) {
    Volume v = ball_in_background(32, VoxelType::Float32, c.background, c.structure);
    v.set_value(0, 0, 0, c.low);
    v.set_value(31, 31, 31, c.high);
    const DefaultTransfer d = default_transfer_function(v);
    EXPECT_EQ(d.preset, "auto") << c.name;
    ASSERT_TRUE(d.tf.validate().ok()) << c.name;
    const TransferTable t = d.tf.bake(v.value_min(), v.value_max());
    EXPECT_EQ(t.lookup(c.background).a, 0.0) << c.name << ": " << d.reason;
    EXPECT_GT(t.lookup(c.structure).a, 0.0) << c.name << ": " << d.reason;
  }
}

// A background mode of a few % with the rest spread over the range (the heart CT among mayavi2's
// examples) would leave most of the box visible, as fog: the lower half of the values stays clear.
TEST(DefaultTransfer, SmallBackgroundModeKeepsTheLowerHalfClear) {
  auto v = Volume::create({32, 32, 32}, VoxelType::Float32);
  ASSERT_TRUE(v.ok());
  std::uint32_t state = 12345;
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i) {
        state = state * 1664525u + 1013904223u;
        const bool background = (state >> 8) % 100 < 8;  // 8 % at 0
        v->set_value(i, j, k, background ? 0.0 : 1.0 + 254.0 * double(state >> 16) / 65536.0);
      }
  const DefaultTransfer d = default_transfer_function(*v);
  const double median = v->histogram().percentile(50.0);
  const TransferTable t = d.tf.bake(v->value_min(), v->value_max());
  EXPECT_EQ(t.lookup(median - 1.0).a, 0.0f) << d.reason;
  EXPECT_GT(t.lookup(0.5 * (median + 255.0)).a, 0.0f) << d.reason;
  EXPECT_NE(d.reason.find("lower half"), std::string::npos) << d.reason;
}

TEST(DefaultTransfer, HounsfieldDataGetsTheBonePreset) {
  // Air at -1000 around a water-like head with a skull of 1000 HU.
  Volume v = ball_in_background(32, VoxelType::Int16, -1000.0, 40.0);
  for (int i = 10; i < 22; ++i) v.set_value(i, 16, 16, 1000.0);
  v.update_range();
  EXPECT_TRUE(looks_like_ct(v.histogram()));
  const DefaultTransfer d = default_transfer_function(v);
  EXPECT_EQ(d.preset, "ct-bone");
  const TransferTable t = d.tf.bake(v.value_min(), v.value_max());
  EXPECT_EQ(t.lookup(40.0).a, 0.0) << "soft tissue hidden";
  EXPECT_GT(t.lookup(1000.0).a, 0.0) << "bone shown";
  // MR-like data (no air at -1000) is not CT.
  EXPECT_FALSE(looks_like_ct(ball_in_background(16, VoxelType::UInt16, 0.0, 800.0).histogram()));
}

TEST(Presets, EveryPresetIsValidForAnyVolume) {
  const Volume v = test::smooth_blobs(16);
  ASSERT_FALSE(presets().empty());
  for (const Preset& p : presets()) {
    auto tf = make_preset(p.name, v);
    ASSERT_TRUE(tf.ok()) << p.name;
    EXPECT_TRUE(tf->validate().ok()) << p.name;
    EXPECT_FALSE(p.summary.empty()) << p.name;
  }
  auto unknown = make_preset("ct-bonee", v);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("ct-bone"), std::string::npos) << unknown.error().message;
}

TEST(WindowLevel, MovesTheVisibleSpanOntoTheWindow) {
  TransferFunction tf;
  tf.points = {{-1000.0, {1, 1, 1}, 0.0}, {100.0, {1, 1, 1}, 0.0}, {300.0, {1, 1, 1}, 0.5}, {1100.0, {1, 1, 1}, 0.9}};
  auto w = tf.windowed(400.0, 200.0, -1000.0, 3000.0);
  ASSERT_TRUE(w.ok()) << w.error().message;
  EXPECT_DOUBLE_EQ(w->points[1].value, 0.0);  // the last clear point before the visible span
  EXPECT_DOUBLE_EQ(w->points[3].value, 400.0);
  EXPECT_DOUBLE_EQ(w->points[2].value, 80.0);
  EXPECT_FALSE(tf.windowed(0.0, 0.0, 0.0, 1.0).ok());
}

// ParaView's midpoint/sharpness curve: linear at sharpness 0, a step at 1, the midpoint moved.
TEST(Import, VtkPiecewiseCurve) {
  EXPECT_DOUBLE_EQ(transfer_import::vtk_piecewise(0.0, 1.0, 0.25, 0.5, 0.0), 0.25);
  EXPECT_DOUBLE_EQ(transfer_import::vtk_piecewise(0.0, 1.0, 0.4, 0.5, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(transfer_import::vtk_piecewise(0.0, 1.0, 0.6, 0.5, 1.0), 1.0);
  EXPECT_NEAR(transfer_import::vtk_piecewise(0.0, 1.0, 0.25, 0.25, 0.0), 0.5, 1e-12);
}

TEST(Import, ParaViewAndSlicerPresetsLoadToTheirTables) {
  TempDir dir;
  // A two-preset ParaView file: normalised values are rescaled onto the data range.
  test::write_bytes(dir.file("pv.json"), R"([
    {"Name": "Grey", "ColorSpace": "RGB", "RGBPoints": [-1, 0, 0, 0, 1, 1, 1, 1], "Points": [-1, 0, 0.5, 0, 1, 0.8, 0.5, 0]},
    {"Name": "HU", "ColorSpace": "Lab", "RGBPoints": [-1000, 0, 0, 1, 2000, 1, 0, 0], "Points": [-1000, 0, 0.5, 0, 2000, 1, 0.5, 0]}])");
  std::vector<std::string> warnings;
  auto grey = TransferFunction::load(dir.file("pv.json") + "#Grey", &warnings);
  ASSERT_TRUE(grey.ok()) << grey.error().message;
  EXPECT_TRUE(grey->normalized);
  const TransferTable g = grey->bake(0.0, 10.0);
  EXPECT_NEAR(g.lookup(5.0).r, std::pow((0.5 + 0.055) / 1.055, 2.4), 1e-3) << "display grey 0.5, linearised";
  EXPECT_NEAR(g.lookup(10.0).r, 1.0, 1e-6);
  auto hu = TransferFunction::load(dir.file("pv.json") + "#HU", &warnings);
  ASSERT_TRUE(hu.ok()) << hu.error().message;
  EXPECT_FALSE(hu->normalized);
  EXPECT_DOUBLE_EQ(hu->points.front().value, -1000.0);
  auto both = TransferFunction::load(dir.file("pv.json"), &warnings);
  ASSERT_FALSE(both.ok());
  EXPECT_NE(both.error().message.find("Grey, HU"), std::string::npos) << both.error().message;

  // A Slicer .vp file and a presets file: HU points as given, gradient opacity and shading warned.
  test::write_bytes(dir.file("bone.vp"), "1\n1\n0.9\n0.1\n0.2\n10\n"
                                         "6 -1000 0 200 0 1000 0.8\n4 0 1 255 0.5\n"
                                         "12 -1000 0 0 0 200 1 0.5 0.3 1000 1 1 1\n");
  warnings.clear();
  auto vp = TransferFunction::load(dir.file("bone.vp"), &warnings);
  ASSERT_TRUE(vp.ok()) << vp.error().message;
  const TransferTable b = vp->bake(-1000.0, 3000.0);
  EXPECT_EQ(b.lookup(100.0).a, 0.0f);
  EXPECT_NEAR(b.lookup(1000.0).a, extinction_from_alpha(0.8, 1.0), 1e-3);
  EXPECT_EQ(warnings.size(), 2u);
  test::write_bytes(dir.file("presets.xml"), R"(<?xml version="1.0"?>
<MRML><VolumeProperty name="CT-Test" shade="0" gradientOpacity="4 0 1 255 1"
  scalarOpacity="4 0 0 100 1" colorTransfer="8 0 1 0 0 100 0 0 1"/></MRML>)");
  warnings.clear();
  auto xml = TransferFunction::load(dir.file("presets.xml") + "#CT-Test", &warnings);
  ASSERT_TRUE(xml.ok()) << xml.error().message;
  EXPECT_TRUE(warnings.empty());
  EXPECT_NEAR(xml->bake(0.0, 100.0).lookup(100.0).b, 1.0, 1e-6);
}

// The default camera frames what the transfer function shows, not the whole box: a small bright
// cube in one corner of a dark volume fills the picture as if it were the volume.
TEST(DefaultView, FramesTheVisiblePart) {
  auto v = Volume::create({32, 32, 32}, VoxelType::UInt8, glm::dvec3(0.5), glm::dvec3(-1.0));
  ASSERT_TRUE(v.ok());
  for (int k = 20; k < 28; ++k)
    for (int j = 4; j < 12; ++j)
      for (int i = 2; i < 10; ++i) v->set_value(i, j, k, 200.0);
  const auto resolved = resolve_scene(Scene{}, *v);
  ASSERT_TRUE(resolved.ok()) << resolved.error().message;
  const Box visible = visible_bounds(*v, resolved->tf);
  // Voxels 2..9, 4..11, 20..27 and one voxel around them, at origin -1 and spacing 0.5.
  EXPECT_EQ(visible.min, glm::dvec3(-1.0 + 0.5 * 1, -1.0 + 0.5 * 3, -1.0 + 0.5 * 19));
  EXPECT_EQ(visible.max, glm::dvec3(-1.0 + 0.5 * 10, -1.0 + 0.5 * 12, -1.0 + 0.5 * 28));
  EXPECT_LT(glm::length(resolved->camera.target - visible.center()), 1e-12);
  const Camera whole = CameraSpec{}.resolve(v->bounds(), 1.0).value();
  EXPECT_LT(glm::length(resolved->camera.position - resolved->camera.target),
            0.5 * glm::length(whole.position - whole.target));
  // Nothing visible: the whole box.
  TransferFunction clear;
  clear.points = {{0.0, glm::dvec3(1.0), 0.0}, {255.0, glm::dvec3(1.0), 0.0}};
  const Box all = visible_bounds(*v, clear);
  EXPECT_EQ(all.min, v->bounds().min);
  EXPECT_EQ(all.max, v->bounds().max);
}

// An oriented NIfTI is seen from the front with superior up; the +x view works for any volume.
TEST(DefaultView, OrientedVolumesFaceTheViewer) {
  TempDir dir;
  test::NiftiSpec spec;
  spec.dim = {3, 4, 4, 4};
  spec.sform_code = 1;
  std::vector<std::int16_t> values(64, 0);
  test::write_bytes(dir.file("head.nii"), test::nifti_header(spec) + test::raw_bytes(values));
  auto v = load_volume(dir.file("head.nii"));
  ASSERT_TRUE(v.ok()) << v.error().message;
  ASSERT_TRUE(v->anatomy.has_value());
  Scene scene;
  auto resolved = resolve_scene(scene, *v);
  ASSERT_TRUE(resolved.ok()) << resolved.error().message;
  // RAS: the front is +y, so an anterior view looks along -y with +z up.
  const glm::dvec3 dir_view = resolved->camera.view_dir();
  EXPECT_NEAR(dir_view.y, -1.0, 1e-9);
  EXPECT_NEAR(resolved->camera.up.z, 1.0, 1e-9);
  ASSERT_EQ(resolved->lights.size(), 1u) << "lit by default, with the camera's key light";
  EXPECT_EQ(resolved->lights[0].space, LightSpace::Camera);

  // NRRD in either anatomical space and MetaImage with an orientation (ITK's physical space is
  // LPS whatever the code says) face the viewer the same way; the anterior view looks along the
  // world's posterior axis.
  std::vector<float> floats(64, 0.0f);
  const std::string nrrd = "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 4 4\nendian: little\nencoding: raw\n";
  test::write_bytes(dir.file("ras.nrrd"), nrrd + "space: right-anterior-superior\n\n" + test::raw_bytes(floats));
  test::write_bytes(dir.file("lps.nrrd"), nrrd + "space: left-posterior-superior\n\n" + test::raw_bytes(floats));
  test::write_bytes(dir.file("rai.mha"), "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_FLOAT\n"
                                         "AnatomicalOrientation = RAI\nElementDataFile = LOCAL\n" +
                                             test::raw_bytes(floats));
  for (const auto& [file, posterior] : {std::pair{"ras.nrrd", -1.0}, {"lps.nrrd", 1.0}, {"rai.mha", 1.0}}) {
    auto oriented = load_volume(dir.file(file));
    ASSERT_TRUE(oriented.ok()) << file << ": " << oriented.error().message;
    ASSERT_TRUE(oriented->anatomy.has_value()) << file;
    auto view = resolve_scene(Scene{}, *oriented);
    ASSERT_TRUE(view.ok()) << view.error().message;
    EXPECT_NEAR(view->camera.view_dir().y, posterior, 1e-9) << file;
    EXPECT_NEAR(view->camera.up.z, 1.0, 1e-9) << file;
  }

  // Unoriented data: patient views are refused, axis views are not.
  const Volume plain = test::smooth_blobs(8);
  scene.camera.view = View::Anterior;
  EXPECT_FALSE(resolve_scene(scene, plain).ok());
  scene.camera.view = View::PlusX;
  auto side = resolve_scene(scene, plain);
  ASSERT_TRUE(side.ok()) << side.error().message;
  EXPECT_NEAR(side->camera.view_dir().x, -1.0, 1e-9);
}

}  // namespace
}  // namespace vkvol
