// Loaders: every format written inside the test (VTK writers, or by hand where VTK has none),
// read back through load_volume and compared voxel by voxel.
#include <gtest/gtest.h>

#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedShortArray.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "io/raw_loader.h"
#include "test_support.h"
#include "volume_files.h"
#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

using test::gzip_of;
using test::make_image;
using test::nifti_header;
using test::NiftiSpec;
using test::pattern;
using test::raw_bytes;
using test::read_bytes;
using test::TempDir;
using test::write_bytes;

void expect_matches(const Volume& v, glm::ivec3 dims, int vtk_type, int component = 0, int components = 1) {
  ASSERT_EQ(v.dims(), dims);
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) {
        const std::size_t n = (std::size_t(k) * dims.y + j) * dims.x + i;
        const double want = pattern(vtk_type, n, component);
        const double got = v.value(i, j, k);
        if (vtk_type == VTK_FLOAT || vtk_type == VTK_DOUBLE)
          ASSERT_FLOAT_EQ(float(got), float(want)) << i << "," << j << "," << k;
        else
          ASSERT_EQ(got, want) << i << "," << j << "," << k;
      }
  (void)components;
}

VoxelType expected_type(int vtk_type) {
  switch (vtk_type) {
    case VTK_UNSIGNED_CHAR: return VoxelType::UInt8;
    case VTK_UNSIGNED_SHORT: return VoxelType::UInt16;
    case VTK_SHORT: return VoxelType::Int16;
    default: return VoxelType::Float32;
  }
}

void write_vti(const std::string& path, vtkImageData* image) { ASSERT_TRUE(test::write_vti(path, image)); }
void write_legacy(const std::string& path, vtkImageData* image) { ASSERT_TRUE(test::write_legacy(path, image)); }
void write_legacy_ascii(const std::string& path, vtkImageData* image) {
  ASSERT_TRUE(test::write_legacy(path, image, false));
}
void write_mha(const std::string& path, vtkImageData* image) { ASSERT_TRUE(test::write_mha(path, image)); }

// ---- Round trips through the VTK writers -------------------------------------------------------

using Writer = void (*)(const std::string&, vtkImageData*);
struct Format {
  const char* ext;
  Writer write;
};
const Format kFormats[] = {{".vti", write_vti}, {".vtk", write_legacy}, {".mha", write_mha}};
const Format kAsciiLegacy = {".vtk", write_legacy_ascii};

TEST(Loaders, VtkWrittenFormatsRoundTripEveryTypeAndValue) {
  TempDir dir;
  const glm::ivec3 dims{5, 4, 3};
  for (const Format& f : {kFormats[0], kFormats[1], kFormats[2], kAsciiLegacy})
    for (int type : {VTK_UNSIGNED_CHAR, VTK_UNSIGNED_SHORT, VTK_SHORT, VTK_FLOAT, VTK_DOUBLE}) {
      // ASCII legacy files print floats to 6 digits: integers only here, floats below.
      if (f.write == kAsciiLegacy.write && (type == VTK_FLOAT || type == VTK_DOUBLE)) continue;
      SCOPED_TRACE(std::string(f.ext) + " type " + std::to_string(type));
      const std::string path = dir.file("v" + std::to_string(type) + f.ext);
      f.write(path, make_image(dims, type));
      auto v = load_volume(path);
      ASSERT_TRUE(v.ok()) << v.error().message;
      EXPECT_EQ(v->type(), expected_type(type));
      EXPECT_DOUBLE_EQ(v->spacing().x, 0.5);
      EXPECT_DOUBLE_EQ(v->spacing().y, 1.25);
      EXPECT_DOUBLE_EQ(v->spacing().z, 2.0);
      EXPECT_DOUBLE_EQ(v->origin().x, -3.0);
      EXPECT_DOUBLE_EQ(v->origin().y, 1.5);
      EXPECT_DOUBLE_EQ(v->origin().z, 10.0);
      expect_matches(*v, dims, type);
      EXPECT_NE(v->description.find(std::filesystem::path(path).filename().string()), std::string::npos);
    }
}

TEST(Loaders, AsciiLegacyFloatsToTheirPrintedDigits) {
  TempDir dir;
  const glm::ivec3 dims{5, 4, 3};
  write_legacy_ascii(dir.file("f.vtk"), make_image(dims, VTK_FLOAT));
  auto v = load_volume(dir.file("f.vtk"));
  ASSERT_TRUE(v.ok()) << v.error().message;
  for (int n = 0; n < dims.x * dims.y * dims.z; ++n) {
    const double want = pattern(VTK_FLOAT, std::size_t(n), 0);
    ASSERT_NEAR(v->value(n % 5, (n / 5) % 4, n / 20), want, 1e-5 * std::max(1.0, std::fabs(want))) << n;
  }
}

// NIfTI (.nii and gzipped .nii.gz): dims, spacing (pixdim) and every value; the qform/sform
// orientation is not applied (docs/FORMATS.md), so the origin is not compared.
TEST(Loaders, NiftiRoundTripsPlainAndGzipped) {
  TempDir dir;
  const glm::ivec3 dims{5, 4, 3};
  for (const char* ext : {".nii", ".nii.gz"})
    for (int type : {VTK_UNSIGNED_CHAR, VTK_SHORT, VTK_FLOAT}) {
      SCOPED_TRACE(std::string(ext) + " type " + std::to_string(type));
      const std::string path = dir.file("v" + std::to_string(type) + ext);
      ASSERT_TRUE(test::write_nifti(path, make_image(dims, type)));
      auto v = load_volume(path);
      ASSERT_TRUE(v.ok()) << v.error().message;
      EXPECT_EQ(v->type(), expected_type(type));
      EXPECT_DOUBLE_EQ(v->spacing().x, 0.5);
      EXPECT_DOUBLE_EQ(v->spacing().y, 1.25);
      EXPECT_DOUBLE_EQ(v->spacing().z, 2.0);
      expect_matches(*v, dims, type);
    }
  write_bytes(dir.file("broken.nii"), std::string(100, 'x'));
  auto broken = load_volume(dir.file("broken.nii"));
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.error().message.find("broken.nii"), std::string::npos) << broken.error().message;
}

TEST(Loaders, Int16FullRangeSurvives) {
  TempDir dir;
  auto image = make_image({4, 2, 1}, VTK_SHORT);
  vtkDataArray* a = image->GetPointData()->GetScalars();
  const double values[8] = {-32768, -32767, -1, 0, 1, 12345, 32766, 32767};
  for (int n = 0; n < 8; ++n) a->SetComponent(n, 0, values[n]);
  for (const Format& f : kFormats) {
    const std::string path = dir.file(std::string("full") + f.ext);
    f.write(path, image);
    auto v = load_volume(path);
    ASSERT_TRUE(v.ok()) << v.error().message;
    ASSERT_EQ(v->type(), VoxelType::Int16);
    for (int n = 0; n < 8; ++n) EXPECT_EQ(v->value(n % 4, n / 4, 0), values[n]) << f.ext;
    EXPECT_EQ(v->value_min(), -32768.0);
    EXPECT_EQ(v->value_max(), 32767.0);
  }
}

TEST(Loaders, MultiComponentNeedsAChoice) {
  TempDir dir;
  const glm::ivec3 dims{3, 3, 2};
  const std::string path = dir.file("rgb.vti");
  write_vti(path, make_image(dims, VTK_UNSIGNED_SHORT, 3));

  auto unchosen = load_volume(path);
  ASSERT_FALSE(unchosen.ok());
  EXPECT_EQ(unchosen.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(unchosen.error().message.find("has 3 components; choose one with --component"), std::string::npos)
      << unchosen.error().message;

  LoadOptions options;
  options.component = 2;
  auto chosen = load_volume(path, options);
  ASSERT_TRUE(chosen.ok()) << chosen.error().message;
  expect_matches(*chosen, dims, VTK_UNSIGNED_SHORT, 2);

  options.component = 3;
  auto out_of_range = load_volume(path, options);
  ASSERT_FALSE(out_of_range.ok());
  EXPECT_NE(out_of_range.error().message.find("3 component"), std::string::npos) << out_of_range.error().message;
}

// ---- Orientation --------------------------------------------------------------------------------

TEST(Loaders, NegativeSpacingIsFlippedKeepingTheWorldBox) {
  TempDir dir;
  const glm::ivec3 dims{4, 3, 2};
  auto image = make_image(dims, VTK_FLOAT, 1, {-0.5, 1.0, -2.0}, {1.0, 0.0, 5.0});
  for (const Format& f : {kFormats[0], kFormats[1]}) {
    const std::string path = dir.file(std::string("neg") + f.ext);
    f.write(path, image);
    auto v = load_volume(path);
    ASSERT_TRUE(v.ok()) << v.error().message;
    EXPECT_DOUBLE_EQ(v->spacing().x, 0.5);
    EXPECT_DOUBLE_EQ(v->spacing().z, 2.0);
    // x ran 1.0 down to -0.5, z from 5 down to 3.
    EXPECT_DOUBLE_EQ(v->origin().x, -0.5);
    EXPECT_DOUBLE_EQ(v->origin().z, 3.0);
    EXPECT_NE(v->description.find("flipped x,z"), std::string::npos) << v->description;
    // Source voxel (0,0,0) sat at the maximum x and z corner.
    EXPECT_FLOAT_EQ(float(v->value(3, 0, 1)), float(pattern(VTK_FLOAT, 0, 0)));
    EXPECT_FLOAT_EQ(float(v->value(0, 2, 0)), float(pattern(VTK_FLOAT, (1 * 3 + 2) * 4 + 3, 0)));
  }
}

TEST(Loaders, DirectionMatrixFlipAndRotation) {
  TempDir dir;
  auto image = make_image({3, 2, 2}, VTK_UNSIGNED_CHAR, 1, {1, 1, 1}, {0, 0, 0});
  image->SetDirectionMatrix(1, 0, 0, 0, -1, 0, 0, 0, 1);
  write_vti(dir.file("flip.vti"), image);
  auto v = load_volume(dir.file("flip.vti"));
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_DOUBLE_EQ(v->origin().y, -1.0);
  EXPECT_EQ(v->value(0, 1, 0), pattern(VTK_UNSIGNED_CHAR, 0, 0));
  EXPECT_NE(v->description.find("flipped y"), std::string::npos);

  // Rotated up to 30°: shown on the nearest axis-aligned grid, and said so.
  double c = std::cos(0.3), s = std::sin(0.3);
  image->SetDirectionMatrix(c, -s, 0, s, c, 0, 0, 0, 1);
  write_vti(dir.file("rot.vti"), image);
  auto slight = load_volume(dir.file("rot.vti"));
  ASSERT_TRUE(slight.ok()) << slight.error().message;
  EXPECT_EQ(slight->dims(), glm::ivec3(3, 2, 2));
  EXPECT_NE(slight->description.find("rotated 17 degrees"), std::string::npos) << slight->description;
  EXPECT_EQ(slight->value(1, 1, 0), pattern(VTK_UNSIGNED_CHAR, 4, 0));
  // Further, the nearest grid would misplace the data: refused, naming the file and the angle.
  c = std::cos(0.7), s = std::sin(0.7);
  image->SetDirectionMatrix(c, -s, 0, s, c, 0, 0, 0, 1);
  write_vti(dir.file("rot40.vti"), image);
  auto rotated = load_volume(dir.file("rot40.vti"));
  ASSERT_FALSE(rotated.ok());
  EXPECT_EQ(rotated.error().code, ErrorCode::Unsupported);
  EXPECT_NE(rotated.error().message.find("rot40.vti"), std::string::npos);
  EXPECT_NE(rotated.error().message.find("40 degrees"), std::string::npos) << rotated.error().message;
}

TEST(Loaders, MetaImageTransformMatrixFlips) {
  TempDir dir;
  const std::vector<float> values{1, 2, 3, 4, 5, 6};
  const std::string header =
      "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
      "TransformMatrix = -1 0 0 0 1 0 0 0 1\nOffset = 10 0 0\nElementSpacing = 2 1 1\n"
      "DimSize = 3 2 1\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n";
  write_bytes(dir.file("t.mha"), header + raw_bytes(values));
  auto v = load_volume(dir.file("t.mha"));
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_DOUBLE_EQ(v->origin().x, 6.0);
  EXPECT_DOUBLE_EQ(v->spacing().x, 2.0);
  EXPECT_EQ(v->value(0, 0, 0), 3.0);
  EXPECT_EQ(v->value(2, 1, 0), 4.0);
  EXPECT_NE(v->description.find("MetaImage"), std::string::npos);

  // A quarter turn: row i of TransformMatrix is axis i's direction (ITK's reading), so the file's
  // i runs along world +y and its j along world -x; the voxels are reordered onto the world axes.
  const std::string turned = "ObjectType = Image\nNDims = 3\nTransformMatrix = 0 1 0 -1 0 0 0 0 1\n"
                             "DimSize = 3 2 1\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n";
  write_bytes(dir.file("r.mha"), turned + raw_bytes(values));
  auto r = load_volume(dir.file("r.mha"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->dims(), glm::ivec3(2, 3, 1));
  EXPECT_DOUBLE_EQ(r->origin().x, -1.0);
  EXPECT_DOUBLE_EQ(r->origin().y, 0.0);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 2; ++x) EXPECT_EQ(r->value(x, y, 0), values[std::size_t(y + 3 * (1 - x))]) << x << "," << y;
  EXPECT_NE(r->description.find("file axes j,i,k along x,y,z"), std::string::npos) << r->description;
  EXPECT_NE(r->description.find("flipped x"), std::string::npos) << r->description;
  EXPECT_FALSE(r->anatomy.has_value()) << "no AnatomicalOrientation: not a patient's data";
}

// ---- NRRD (VTK 9.1 has no writer) ---------------------------------------------------------------

TEST(Loaders, NrrdAttachedDetachedAndDirections) {
  TempDir dir;
  const glm::ivec3 dims{4, 5, 6};  // a first axis <= 9 that vtkNrrdReader alone takes for components
  std::vector<std::int16_t> values(4 * 5 * 6);
  for (std::size_t n = 0; n < values.size(); ++n) values[n] = std::int16_t(pattern(VTK_SHORT, n, 0));

  const std::string attached = "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 5 6\nspacings: 0.5 1.25 2\n"
                               "endian: big\nencoding: raw\n\n";
  write_bytes(dir.file("a.nrrd"), attached + raw_bytes(values, true));
  auto a = load_volume(dir.file("a.nrrd"));
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_EQ(a->type(), VoxelType::Int16);
  EXPECT_DOUBLE_EQ(a->spacing().y, 1.25);
  expect_matches(*a, dims, VTK_SHORT);

  const std::string detached =
      "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 5 6\nspace: right-anterior-superior\n"
      "space directions: (-0.5,0,0) (0,1.25,0) (0,0,2)\nspace origin: (1,2,3)\nendian: little\n"
      "encoding: raw\ndata file: d.raw\n";
  std::vector<float> fvalues(values.begin(), values.end());
  write_bytes(dir.file("d.nhdr"), detached);
  write_bytes(dir.file("d.raw"), raw_bytes(fvalues));
  auto d = load_volume(dir.file("d.nhdr"));
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ(d->type(), VoxelType::Float32);
  EXPECT_DOUBLE_EQ(d->origin().x, 1.0 - 3 * 0.5);
  EXPECT_DOUBLE_EQ(d->origin().z, 3.0);
  EXPECT_DOUBLE_EQ(d->spacing().x, 0.5);
  EXPECT_EQ(d->value(3, 0, 0), double(values[0]));
  EXPECT_EQ(d->value(0, 4, 5), double(values[(5 * 5 + 4) * 4 + 3]));

  const std::string four_d = "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 3 2 2\nencoding: raw\n\n";
  std::string bytes;
  for (int n = 0; n < 24; ++n) bytes.push_back(char(n));
  write_bytes(dir.file("c.nrrd"), four_d + bytes);
  LoadOptions options;
  options.component = 1;
  auto c = load_volume(dir.file("c.nrrd"), options);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->dims(), glm::ivec3(3, 2, 2));
  EXPECT_EQ(c->value(2, 1, 1), 23.0);
  EXPECT_FALSE(load_volume(dir.file("c.nrrd")).ok());
}

// vkvol reads NRRD and MetaImage itself (vtkNrrdReader left an ASCII volume uninitialised and
// vtkMetaImageReader accepted any compressed payload); every encoding is checked value by value.

// vtkXMLImageDataReader returns a cut appended section without an error and with the rest of
// the array unset; vkvol reads VTI itself and checks every block against the file (vti_loader.cpp).
TEST(Loaders, VtiCutShortFailsInEveryEncoding) {
  TempDir dir;
  auto image = make_image({20, 20, 20}, VTK_FLOAT);
  for (test::VtiEncoding e : {test::VtiEncoding::Ascii, test::VtiEncoding::Binary, test::VtiEncoding::Appended,
                              test::VtiEncoding::AppendedRaw, test::VtiEncoding::Compressed}) {
    const std::string good = dir.file("good" + std::to_string(int(e)) + ".vti");
    ASSERT_TRUE(test::write_vti(good, image, e));
    ASSERT_TRUE(load_volume(good).ok());
    const std::string full = read_bytes(good);
    for (double keep : {0.95, 0.66, 0.3}) {
      SCOPED_TRACE("encoding " + std::to_string(int(e)) + ", kept " + std::to_string(keep));
      const std::string cut = dir.file("cut.vti");
      write_bytes(cut, full.substr(0, std::size_t(double(full.size()) * keep)));
      auto v = load_volume(cut);
      ASSERT_FALSE(v.ok()) << "a cut file loaded";
      EXPECT_NE(v.error().message.find("cut.vti"), std::string::npos) << v.error().message;
    }
  }
}

// NIfTI headers built field by field, so every variant is exact: version 1 and 2, byte order,
// scaling, more than three dimensions, and fields a hostile file gets wrong.
TEST(Loaders, NiftiVersionsByteOrdersScalingAndVolumes) {
  TempDir dir;
  std::vector<std::int16_t> values(3 * 2 * 2 * 2);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = std::int16_t(int(i) * 300 - 2000);
  for (int version : {1, 2})
    for (bool be : {false, true}) {
      SCOPED_TRACE("version " + std::to_string(version) + (be ? " big-endian" : " little-endian"));
      NiftiSpec spec;
      spec.version = version, spec.big_endian = be;
      spec.dim = {4, 3, 2, 2, 2};  // two volumes of 3x2x2
      const std::string file = nifti_header(spec) + raw_bytes(values, be);
      write_bytes(dir.file("v.nii"), file);
      write_bytes(dir.file("v.nii.gz"), gzip_of(file));
      for (const char* name : {"v.nii", "v.nii.gz"}) {
        LoadOptions second;
        second.component = 1;
        auto v = load_volume(dir.file(name), second);
        ASSERT_TRUE(v.ok()) << name << ": " << v.error().message;
        EXPECT_EQ(v->type(), VoxelType::Int16);
        EXPECT_EQ(v->dims(), glm::ivec3(3, 2, 2));
        EXPECT_DOUBLE_EQ(v->spacing().z, 1.5);
        for (int n = 0; n < 12; ++n) ASSERT_EQ(v->value(n % 3, (n / 3) % 2, n / 6), double(values[std::size_t(12 + n)])) << name;
        EXPECT_FALSE(load_volume(dir.file(name)).ok()) << "two volumes need --component";
      }
    }
  // scl_slope/scl_inter give the data's real values, as float.
  NiftiSpec scaled;
  scaled.dim = {3, 3, 2, 2};
  scaled.slope = 0.5, scaled.inter = 10.0;
  write_bytes(dir.file("s.nii"), nifti_header(scaled) + raw_bytes(std::vector<std::int16_t>(values.begin(), values.begin() + 12)));
  auto s = load_volume(dir.file("s.nii"));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->type(), VoxelType::Float32);
  EXPECT_EQ(s->value(1, 0, 0), 0.5 * values[1] + 10.0);
}

// Where a NIfTI grid lies: the sform when its code is set, else the qform (with qfac), else
// pixdim alone in no patient frame.
TEST(Loaders, NiftiQformAndSformPlaceTheGridInRas) {
  TempDir dir;
  std::vector<std::int16_t> values(3 * 2 * 2);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = std::int16_t(i);
  const auto load = [&](const NiftiSpec& spec) {
    write_bytes(dir.file("o.nii"), nifti_header(spec) + raw_bytes(values));
    auto v = load_volume(dir.file("o.nii"));
    EXPECT_TRUE(v.ok()) << v.error().message;
    return v.ok() ? std::move(v).value() : Volume{};
  };
  // No matrix: qfac means nothing (it belongs to the qform), the grid is pixdim from 0.
  NiftiSpec plain;
  plain.pixdim0 = -1.0f;
  const Volume p = load(plain);
  EXPECT_EQ(p.value(0, 0, 0), 0.0);
  EXPECT_EQ(p.origin(), glm::dvec3(0.0));
  EXPECT_FALSE(p.anatomy.has_value());

  // The qform: identity rotation, qfac -1 mirrors the slice axis, the offset places voxel 0.
  NiftiSpec q = plain;
  q.qform_code = 1;
  q.qoffset[0] = 10, q.qoffset[1] = 20, q.qoffset[2] = 30;
  const Volume qv = load(q);
  ASSERT_TRUE(qv.anatomy.has_value());
  EXPECT_EQ(*qv.anatomy, AnatomicalFrame::ras());
  EXPECT_EQ(qv.value(0, 0, 0), double(values[6]));  // the slices run backwards
  EXPECT_EQ(qv.value(0, 0, 1), double(values[0]));
  EXPECT_DOUBLE_EQ(qv.origin().z, 30.0 - 1.5);
  EXPECT_DOUBLE_EQ(qv.origin().x, 10.0);
  EXPECT_NE(qv.description.find("flipped z"), std::string::npos) << qv.description;

  // A quarter turn about z in the qform: the file's i runs along world +y, its j along -x.
  NiftiSpec turned = plain;
  turned.pixdim0 = 1.0f;
  turned.qform_code = 1;
  turned.quatern[2] = std::sqrt(0.5);  // d = sin(45°)
  const Volume t = load(turned);
  EXPECT_EQ(t.dims(), glm::ivec3(2, 3, 2));
  EXPECT_DOUBLE_EQ(t.spacing().x, 1.0);
  EXPECT_DOUBLE_EQ(t.spacing().y, 0.5);
  EXPECT_EQ(t.value(1, 0, 0), double(values[0]));  // world x runs against the file's j
  EXPECT_EQ(t.value(0, 2, 0), double(values[2 + 3]));

  // The sform wins over the qform; a negative x column is a left-to-right (LAS) file.
  NiftiSpec s = turned;
  s.sform_code = 2;
  s.srow[0][0] = -3.0, s.srow[0][3] = 78.0;
  s.srow[1][1] = 3.0, s.srow[1][3] = -112.0;
  s.srow[2][2] = 3.0, s.srow[2][3] = -50.0;
  const Volume sv = load(s);
  EXPECT_EQ(sv.dims(), glm::ivec3(3, 2, 2));
  EXPECT_EQ(sv.spacing(), glm::dvec3(3.0));
  EXPECT_DOUBLE_EQ(sv.origin().x, 78.0 - 6.0);
  EXPECT_DOUBLE_EQ(sv.origin().y, -112.0);
  EXPECT_EQ(sv.value(0, 0, 0), double(values[2]));
  EXPECT_EQ(*sv.anatomy, AnatomicalFrame::ras());
}

TEST(Loaders, NiftiHostileHeadersFailNamingTheFile) {
  TempDir dir;
  auto expect_failure = [&](const NiftiSpec& spec, const std::string& data, const char* needle) {
    write_bytes(dir.file("h.nii"), nifti_header(spec) + data);
    auto v = load_volume(dir.file("h.nii"));
    ASSERT_FALSE(v.ok()) << needle;
    EXPECT_NE(v.error().message.find("h.nii"), std::string::npos) << v.error().message;
    EXPECT_NE(v.error().message.find(needle), std::string::npos) << v.error().message;
  };
  const std::string data(24, '\1');
  NiftiSpec n;
  n.datatype = 0x6c69;  // the field fuzz_nifti found vtkNIFTIImageReader crashing on
  expect_failure(n, data, "datatype");
  n = NiftiSpec{};
  n.dim = {9, 3, 2, 2};
  expect_failure(n, data, "dim[0]");
  n = NiftiSpec{};
  n.dim = {3, 3, -2, 2};
  expect_failure(n, data, "dim[2]");
  n = NiftiSpec{};
  n.dim = {3, 1024, 1024, 1024};
  expect_failure(n, data, "truncated");
  n = NiftiSpec{};
  n.vox_offset = 100;
  expect_failure(n, data, "vox_offset");
  write_bytes(dir.file("h.nii.gz"), gzip_of(nifti_header(NiftiSpec{})).substr(0, 40));
  EXPECT_FALSE(load_volume(dir.file("h.nii.gz")).ok());
}

TEST(Loaders, NrrdAsciiLoadsEveryValue) {
  TempDir dir;
  std::string text = "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 4 4\nencoding: ascii\n\n";
  for (int n = 1; n <= 64; ++n) text += std::to_string(n) + (n % 5 ? " " : "\n");
  write_bytes(dir.file("a.nrrd"), text);
  auto v = load_volume(dir.file("a.nrrd"));
  ASSERT_TRUE(v.ok()) << v.error().message;
  for (int n = 0; n < 64; ++n) EXPECT_EQ(v->value(n % 4, (n / 4) % 4, n / 16), double(n + 1)) << n;
  EXPECT_EQ(v->value_min(), 1.0);
  EXPECT_EQ(v->value_max(), 64.0);
  // Too few values, or one that is not a number, is an error naming the file.
  write_bytes(dir.file("short.nrrd"), "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 4 4\nencoding: ascii\n\n1 2 3");
  EXPECT_FALSE(load_volume(dir.file("short.nrrd")).ok());
  write_bytes(dir.file("word.nrrd"), "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 1 1\nencoding: ascii\n\n1 x\n");
  auto word = load_volume(dir.file("word.nrrd"));
  ASSERT_FALSE(word.ok());
  EXPECT_NE(word.error().message.find("'x'"), std::string::npos) << word.error().message;
}

TEST(Loaders, NrrdGzipBigEndianComponentsAndSkips) {
  TempDir dir;
  std::vector<std::uint16_t> values(2 * 3 * 4 * 5);
  for (std::size_t n = 0; n < values.size(); ++n) values[n] = std::uint16_t(pattern(VTK_UNSIGNED_SHORT, n, 0));
  const std::string header = "NRRD0004\ntype: ushort\ndimension: 4\nsizes: 2 3 4 5\nendian: big\nencoding: gzip\n\n";
  write_bytes(dir.file("g.nrrd"), header + gzip_of(raw_bytes(values, true)));
  LoadOptions second;
  second.component = 1;
  auto g = load_volume(dir.file("g.nrrd"), second);
  ASSERT_TRUE(g.ok()) << g.error().message;
  EXPECT_EQ(g->type(), VoxelType::UInt16);
  for (int n = 0; n < 3 * 4 * 5; ++n) ASSERT_EQ(g->value(n % 3, (n / 3) % 4, n / 12), double(values[std::size_t(2 * n + 1)]));

  // A detached file with a text preamble: two lines, then 3 bytes, then the samples; and byte
  // skip -1 (the samples end the file).
  std::vector<std::uint8_t> bytes(24);
  for (std::size_t n = 0; n < bytes.size(); ++n) bytes[n] = std::uint8_t(7 * n);
  write_bytes(dir.file("data.bin"), "first line\nsecond\nXYZ" + raw_bytes(bytes));
  write_bytes(dir.file("s.nhdr"), "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 3 4\nencoding: raw\n"
                                  "line skip: 2\nbyte skip: 3\ndata file: data.bin\n");
  write_bytes(dir.file("e.nhdr"), "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 3 4\nencoding: raw\n"
                                  "byte skip: -1\ndata file: data.bin\n");
  for (const char* name : {"s.nhdr", "e.nhdr"}) {
    auto v = load_volume(dir.file(name));
    ASSERT_TRUE(v.ok()) << name << ": " << v.error().message;
    for (int n = 0; n < 24; ++n) ASSERT_EQ(v->value(n % 2, (n / 2) % 3, n / 6), double(bytes[std::size_t(n)])) << name;
  }
}

TEST(Loaders, MetaImageCompressedByVtkRoundTripsEveryType) {
  TempDir dir;
  const glm::ivec3 dims{5, 4, 3};
  for (int type : {VTK_UNSIGNED_CHAR, VTK_UNSIGNED_SHORT, VTK_SHORT, VTK_FLOAT, VTK_DOUBLE}) {
    SCOPED_TRACE("type " + std::to_string(type));
    const std::string path = dir.file("z" + std::to_string(type) + ".mha");
    ASSERT_TRUE(test::write_mha(path, make_image(dims, type), true));
    ASSERT_NE(read_bytes(path).find("CompressedData = True"), std::string::npos);
    auto v = load_volume(path);
    ASSERT_TRUE(v.ok()) << v.error().message;
    EXPECT_EQ(v->type(), expected_type(type));
    EXPECT_DOUBLE_EQ(v->spacing().y, 1.25);
    EXPECT_DOUBLE_EQ(v->origin().z, 10.0);
    expect_matches(*v, dims, type);
  }
}

TEST(Loaders, MetaImageDetachedHeaderSizeChannelsAndAscii) {
  TempDir dir;
  std::vector<std::int32_t> values(2 * 3 * 4 * 2);
  for (std::size_t n = 0; n < values.size(); ++n) values[n] = std::int32_t(n * 1000) - 20000;
  write_bytes(dir.file("d.raw"), std::string(16, 'H') + raw_bytes(values, true));
  write_bytes(dir.file("d.mhd"), "ObjectType = Image\nNDims = 3\nDimSize = 2 3 4\nElementType = MET_INT\n"
                                 "ElementNumberOfChannels = 2\nBinaryDataByteOrderMSB = True\nHeaderSize = 16\n"
                                 "ElementSpacing = 1 2 3\nOffset = 4 5 6\nElementDataFile = d.raw\n");
  LoadOptions second;
  second.component = 1;
  auto d = load_volume(dir.file("d.mhd"), second);
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ(d->type(), VoxelType::Float32);
  EXPECT_DOUBLE_EQ(d->spacing().z, 3.0);
  EXPECT_DOUBLE_EQ(d->origin().y, 5.0);
  for (int n = 0; n < 24; ++n) ASSERT_EQ(d->value(n % 2, (n / 2) % 3, n / 6), double(values[std::size_t(2 * n + 1)]));
  EXPECT_FALSE(load_volume(dir.file("d.mhd")).ok()) << "two channels need --component";

  write_bytes(dir.file("a.mha"), "ObjectType = Image\nNDims = 2\nDimSize = 3 2\nElementType = MET_SHORT\n"
                                 "BinaryData = False\nElementDataFile = LOCAL\n-3 -2 -1\n0 1 2\n");
  auto a = load_volume(dir.file("a.mha"));
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_EQ(a->dims(), glm::ivec3(3, 2, 1));
  EXPECT_EQ(a->value(0, 0, 0), -3.0);
  EXPECT_EQ(a->value(2, 1, 0), 2.0);

  // A key given twice is an error rather than a silent choice.
  write_bytes(dir.file("twice.mha"), "NDims = 3\nDimSize = 2 2 2\nDimSize = 4 4 4\nElementType = MET_UCHAR\n"
                                     "ElementDataFile = LOCAL\n12345678");
  auto twice = load_volume(dir.file("twice.mha"));
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.error().message.find("DimSize"), std::string::npos) << twice.error().message;
}

// ---- Non-finite voxels --------------------------------------------------------------------------

TEST(Loaders, NonFiniteVoxelsFollowTheRule) {
  TempDir dir;
  auto image = make_image({3, 2, 1}, VTK_FLOAT, 1, {1, 1, 1}, {0, 0, 0});
  vtkDataArray* a = image->GetPointData()->GetScalars();
  const float inf = std::numeric_limits<float>::infinity();
  const float values[6] = {std::nanf(""), 2.0f, -inf, 7.0f, inf, -1.0f};
  for (int n = 0; n < 6; ++n) a->SetComponent(n, 0, double(values[n]));
  write_vti(dir.file("nan.vti"), image);
  auto v = load_volume(dir.file("nan.vti"));
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v->value(0, 0, 0), -1.0);  // NaN -> finite min
  EXPECT_EQ(v->value(2, 0, 0), -1.0);  // -Inf -> finite min
  EXPECT_EQ(v->value(1, 1, 0), 7.0);   // +Inf -> finite max
  EXPECT_EQ(v->value(1, 0, 0), 2.0);
  EXPECT_NE(v->description.find("replaced 3 non-finite voxels"), std::string::npos) << v->description;

  for (int n = 0; n < 6; ++n) a->SetComponent(n, 0, std::nan(""));
  write_vti(dir.file("allnan.vti"), image);
  auto all = load_volume(dir.file("allnan.vti"));
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->value_min(), 0.0);
  EXPECT_EQ(all->value_max(), 0.0);
}

// ---- Broken files -------------------------------------------------------------------------------

void expect_error_naming(const std::string& path) {
  auto v = load_volume(path);
  ASSERT_FALSE(v.ok()) << path << " loaded";
  EXPECT_NE(v.error().message.find(std::filesystem::path(path).filename().string()), std::string::npos)
      << v.error().message;
}

TEST(Loaders, GarbageAndTruncatedFilesFailWithTheFileName) {
  TempDir dir;
  std::string garbage;
  for (int n = 0; n < 4096; ++n) garbage.push_back(char((n * 7919 + 13) % 251));
  auto image = make_image({8, 8, 8}, VTK_UNSIGNED_SHORT);
  for (const Format& f : kFormats) {
    write_bytes(dir.file(std::string("garbage") + f.ext), garbage);
    expect_error_naming(dir.file(std::string("garbage") + f.ext));
    const std::string good = dir.file(std::string("good") + f.ext);
    f.write(good, image);
    const std::string full = read_bytes(good);
    write_bytes(dir.file(std::string("cut") + f.ext), full.substr(0, full.size() * 2 / 3));
    expect_error_naming(dir.file(std::string("cut") + f.ext));
  }
  write_bytes(dir.file("garbage.nrrd"), garbage);
  expect_error_naming(dir.file("garbage.nrrd"));
  write_bytes(dir.file("garbage2.nrrd"), "NRRD0004\n" + garbage);
  expect_error_naming(dir.file("garbage2.nrrd"));
  const std::string header = "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 8 8 8\nendian: little\nencoding: raw\n\n";
  write_bytes(dir.file("cut.nrrd"), header + std::string(700, '\1'));
  auto cut = load_volume(dir.file("cut.nrrd"));
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.error().message.find("cut.nrrd: truncated data, expected 512 values, got 350"), std::string::npos)
      << cut.error().message;
  write_bytes(dir.file("cut.raw"), std::string(700, '\1'));
  LoadOptions options;
  options.raw.dims = {8, 8, 8};
  options.raw.type = "uint16";
  expect_error_naming(dir.file("cut.raw"));  // no layout given
  auto raw = load_volume(dir.file("cut.raw"), options);
  ASSERT_FALSE(raw.ok());
  EXPECT_NE(raw.error().message.find("cut.raw"), std::string::npos);
}

TEST(Loaders, MissingFileAndUnknownExtension) {
  TempDir dir;
  auto missing = load_volume(dir.file("nope.vti"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::Io);
  EXPECT_NE(missing.error().message.find("cannot open " + dir.file("nope.vti")), std::string::npos);
  write_bytes(dir.file("x.tiff"), "abc");
  auto unknown = load_volume(dir.file("x.tiff"));
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(unknown.error().message.find(".nrrd"), std::string::npos);
}

// ---- Raw ----------------------------------------------------------------------------------------

TEST(Loaders, RawBigEndianWithHeaderAndSpacing) {
  TempDir dir;
  std::vector<std::uint16_t> values(3 * 2 * 2);
  for (std::size_t n = 0; n < values.size(); ++n) values[n] = std::uint16_t(n * 5000 + 7);
  write_bytes(dir.file("v.raw"), std::string(16, 'H') + raw_bytes(values, true));
  LoadOptions options;
  options.raw.dims = {3, 2, 2};
  options.raw.type = "uint16";
  options.raw.big_endian = true;
  options.raw.header_bytes = 16;
  options.raw.spacing = {1, 2, -3};
  options.raw.origin = {0, 0, 6};
  auto v = load_volume(dir.file("v.raw"), options);
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v->type(), VoxelType::UInt16);
  EXPECT_DOUBLE_EQ(v->origin().z, 3.0);
  EXPECT_DOUBLE_EQ(v->spacing().z, 3.0);
  EXPECT_EQ(v->value(0, 0, 1), 7.0);  // z flipped
  EXPECT_EQ(v->value(2, 1, 0), double(values[11]));
}

TEST(Loaders, RawLayoutErrors) {
  RawLayout layout;
  layout.dims = {2, 2, 2};
  layout.type = "float32";
  std::vector<std::byte> bytes(31);
  auto wrong = io::parse_raw_volume(bytes, layout, "mem.raw");
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("mem.raw: raw file is 31 bytes, expected 32"), std::string::npos)
      << wrong.error().message;

  layout.type = "float16";
  auto bad_type = io::parse_raw_volume(bytes, layout, "mem.raw");
  ASSERT_FALSE(bad_type.ok());
  EXPECT_NE(bad_type.error().message.find("unknown raw type 'float16'"), std::string::npos);

  layout.type = "uint8";
  layout.dims = {2, 0, 2};
  auto zero = io::parse_raw_volume(bytes, layout, "mem.raw");
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.error().message.find("dims must be positive"), std::string::npos);

  layout.dims = {1 << 30, 1 << 30, 1 << 30};
  layout.type = "float64";
  layout.header_bytes = ~std::uint64_t(0) - 4;
  auto huge = io::parse_raw_volume(bytes, layout, "mem.raw");
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.error().message.find("too large"), std::string::npos) << huge.error().message;
}

TEST(Loaders, RawTypesConvertAndSanitise) {
  RawLayout layout;
  layout.dims = {4, 1, 1};
  layout.type = "float64";
  const std::vector<double> d{1.5, std::nan(""), 1e300, -2.0};  // 1e300 overflows float: +Inf
  auto v = io::parse_raw_volume(std::as_bytes(std::span(d)), layout, "d.raw");
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v->type(), VoxelType::Float32);
  EXPECT_EQ(v->value(1, 0, 0), -2.0);
  EXPECT_EQ(v->value(2, 0, 0), 1.5);
  EXPECT_NE(v->description.find("replaced 2 non-finite voxels"), std::string::npos);

  layout.type = "int8";
  const std::vector<std::int8_t> c{-128, -1, 0, 127};
  auto i8 = io::parse_raw_volume(std::as_bytes(std::span(c)), layout, "c.raw");
  ASSERT_TRUE(i8.ok());
  EXPECT_EQ(i8->type(), VoxelType::Float32);
  EXPECT_EQ(i8->value(0, 0, 0), -128.0);
  EXPECT_EQ(i8->value(3, 0, 0), 127.0);
}

// ---- DICOM (written by hand: explicit VR little endian) -----------------------------------------

void put16(std::string& s, std::uint16_t v) { s.push_back(char(v & 0xff)), s.push_back(char(v >> 8)); }
void put32(std::string& s, std::uint32_t v) { put16(s, std::uint16_t(v & 0xffff)), put16(s, std::uint16_t(v >> 16)); }
void element(std::string& s, std::uint16_t group, std::uint16_t elem, const char* vr, std::string value) {
  if (value.size() % 2) value.push_back(std::string(vr) == "UI" ? '\0' : ' ');
  put16(s, group);
  put16(s, elem);
  s += vr;
  const std::string v(vr);
  if (v == "OB" || v == "OW") {
    put16(s, 0);
    put32(s, std::uint32_t(value.size()));
  } else {
    put16(s, std::uint16_t(value.size()));
  }
  s += value;
}
std::string us(std::uint16_t v) {
  std::string s;
  put16(s, v);
  return s;
}

void write_dicom_slice(const std::string& path, int rows, int cols, int slice, const std::vector<std::int16_t>& pixels) {
  const std::string sop_class = "1.2.840.10008.5.1.4.1.1.7", instance = "1.2.3.4.5." + std::to_string(slice + 1);
  std::string meta;
  element(meta, 0x0002, 0x0001, "OB", std::string("\0\1", 2));
  element(meta, 0x0002, 0x0002, "UI", sop_class);
  element(meta, 0x0002, 0x0003, "UI", instance);
  element(meta, 0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
  std::string file(128, '\0');
  file += "DICM";
  element(file, 0x0002, 0x0000, "UL", "");
  file.resize(file.size() - 2);  // UL is 4 bytes: rewrite with the value
  put16(file, 4);
  put32(file, std::uint32_t(meta.size()));
  file += meta;
  element(file, 0x0008, 0x0016, "UI", sop_class);
  element(file, 0x0008, 0x0018, "UI", instance);
  element(file, 0x0008, 0x0060, "CS", "OT");
  element(file, 0x0018, 0x0050, "DS", "2.5");
  element(file, 0x0020, 0x000D, "UI", "1.2.3.4");
  element(file, 0x0020, 0x000E, "UI", "1.2.3.4.5");
  element(file, 0x0020, 0x0013, "IS", std::to_string(slice + 1));
  element(file, 0x0020, 0x0032, "DS", "-10\\20\\" + std::to_string(30.0 + 2.5 * slice).substr(0, 4));
  element(file, 0x0020, 0x0037, "DS", "1\\0\\0\\0\\1\\0");
  element(file, 0x0028, 0x0002, "US", us(1));
  element(file, 0x0028, 0x0004, "CS", "MONOCHROME2");
  element(file, 0x0028, 0x0010, "US", us(std::uint16_t(rows)));
  element(file, 0x0028, 0x0011, "US", us(std::uint16_t(cols)));
  element(file, 0x0028, 0x0030, "DS", "0.75\\0.5");  // row spacing (y) \ column spacing (x)
  element(file, 0x0028, 0x0100, "US", us(16));
  element(file, 0x0028, 0x0101, "US", us(16));
  element(file, 0x0028, 0x0102, "US", us(15));
  element(file, 0x0028, 0x0103, "US", us(1));
  element(file, 0x7FE0, 0x0010, "OW", raw_bytes(pixels));
  write_bytes(path, file);
}

TEST(Loaders, DicomSeriesFromDirectory) {
  TempDir dir;
  const int rows = 3, cols = 4, slices = 3;
  std::filesystem::create_directory(dir.path() / "series");
  auto value = [](int col, int row, int slice) { return std::int16_t(-1000 + 100 * slice + 10 * row + col); };
  for (int s = 0; s < slices; ++s) {
    std::vector<std::int16_t> pixels;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) pixels.push_back(value(c, r, s));
    write_dicom_slice((dir.path() / "series" / ("im" + std::to_string(s) + ".dcm")).string(), rows, cols, s, pixels);
  }
  auto v = load_volume((dir.path() / "series").string());
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v->dims(), glm::ivec3(cols, rows, slices));
  EXPECT_EQ(v->type(), VoxelType::Int16);
  EXPECT_DOUBLE_EQ(v->spacing().x, 0.5);
  EXPECT_DOUBLE_EQ(v->spacing().y, 0.75);
  EXPECT_NEAR(v->spacing().z, 2.5, 1e-6);
  EXPECT_NEAR(v->origin().x, -10.0, 1e-6);
  EXPECT_NEAR(v->origin().y, 20.0, 1e-6);
  EXPECT_NEAR(v->origin().z, 30.0, 1e-6);
  for (int s = 0; s < slices; ++s)
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) EXPECT_EQ(v->value(c, r, s), value(c, r, s)) << c << "," << r << "," << s;
  EXPECT_NE(v->description.find("DICOM"), std::string::npos);
}

TEST(Loaders, DemoSourcesGoThroughLoadVolume) {
  auto v = load_volume("demo:shell?n=8");
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v->dims(), glm::ivec3(8));
}

// A region (a brick, vkvol/bricks.h) equals the same voxels of the whole volume, at the same
// world positions, in every format: read alone (raw, NRRD, MetaImage, legacy VTK, VTI in each of
// its encodings, NIfTI plain and gzipped; raw and compressed, flipped axes too) or generated
// whole and cut (demo).
TEST(Loaders, RegionEqualsThatPartOfTheWholeVolume) {
  TempDir dir;
  const glm::ivec3 dims(7, 5, 6);
  auto image = make_image(dims, VTK_FLOAT);
  write_vti(dir.file("v.vti"), image);
  write_vti(dir.file("ascii.vti"), image, test::VtiEncoding::Ascii);
  write_vti(dir.file("binary.vti"), image, test::VtiEncoding::Binary);
  write_vti(dir.file("raw.vti"), image, test::VtiEncoding::AppendedRaw);
  write_vti(dir.file("zlib.vti"), image, test::VtiEncoding::Compressed);
  test::write_nifti(dir.file("v.nii"), image);
  test::write_nifti(dir.file("v.nii.gz"), image);
  write_legacy(dir.file("v.vtk"), image);
  write_mha(dir.file("v.mha"), image);
  std::vector<float> values(std::size_t(dims.x * dims.y * dims.z));
  for (std::size_t n = 0; n < values.size(); ++n) values[n] = float(pattern(VTK_FLOAT, n, 0));
  write_bytes(dir.file("v.raw"), raw_bytes(values));
  const std::string nrrd = "NRRD0004\ntype: float\ndimension: 3\nsizes: 7 5 6\nspace: right-anterior-superior\n"
                           "space directions: (-0.5,0,0) (0,1.25,0) (0,0,-2)\nspace origin: (1,2,3)\nendian: little\n";
  write_bytes(dir.file("raw.nrrd"), nrrd + "encoding: raw\n\n" + raw_bytes(values));
  write_bytes(dir.file("gz.nrrd"), nrrd + "encoding: gzip\n\n" + gzip_of(raw_bytes(values)));

  const VoxelRegion part{{1, 2, 1}, {5, 4, 6}};
  for (const std::string name : {"v.vti", "ascii.vti", "binary.vti", "raw.vti", "zlib.vti", "v.vtk", "v.mha", "v.raw",
                                 "raw.nrrd", "gz.nrrd", "v.nii", "v.nii.gz", "demo:cloud?n=9"}) {
    LoadOptions options;
    if (name == "v.raw") options.raw = {dims, "float32"};
    const std::string source = name.rfind("demo:", 0) == 0 ? name : dir.file(name);
    auto whole = load_volume(source, options);
    ASSERT_TRUE(whole.ok()) << whole.error().message;
    glm::ivec3 seen(0);
    options.region = [&](glm::ivec3 d) -> Result<VoxelRegion> {
      seen = d;
      return part;
    };
    auto cut = load_volume(source, options);
    ASSERT_TRUE(cut.ok()) << name << ": " << cut.error().message;
    EXPECT_EQ(seen, whole->dims()) << name;
    ASSERT_EQ(cut->dims(), part.end - part.first) << name;
    EXPECT_EQ(cut->spacing(), whole->spacing()) << name;
    const glm::dvec3 at = whole->origin() + glm::dvec3(part.first) * whole->spacing();
    EXPECT_NEAR(glm::length(cut->origin() - at), 0.0, 1e-12) << name;
    for (int k = 0; k < cut->dims().z; ++k)
      for (int j = 0; j < cut->dims().y; ++j)
        for (int i = 0; i < cut->dims().x; ++i)
          ASSERT_EQ(cut->value(i, j, k), whole->value(i + part.first.x, j + part.first.y, k + part.first.z))
              << name << " " << i << "," << j << "," << k;
  }
  LoadOptions outside;
  outside.region = [](glm::ivec3 d) -> Result<VoxelRegion> { return VoxelRegion{{0, 0, 0}, d + 1}; };
  auto refused = load_volume(dir.file("v.mha"), outside);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("outside"), std::string::npos) << refused.error().message;
}

}  // namespace
}  // namespace vkvol
