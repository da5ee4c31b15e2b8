// Loaders: every format written inside the test (VTK writers, or by hand where VTK has none),
// read back through load_volume and compared voxel by voxel.
#include <gtest/gtest.h>

#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredPointsWriter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedShortArray.h>
#include <vtkXMLImageDataWriter.h>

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
#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

using test::TempDir;

// A value that differs at every voxel and component and spans the type's range.
double pattern(int vtk_type, std::size_t n, int c) {
  const std::uint64_t h = (n * 2654435761u + std::uint64_t(c) * 40503u) % 65536u;
  switch (vtk_type) {
    case VTK_UNSIGNED_CHAR: return double(h % 256);
    case VTK_UNSIGNED_SHORT: return double(h);
    case VTK_SHORT: return double(h) - 32768.0;
    default: return (double(h) - 30000.0) * 0.37;
  }
}

vtkSmartPointer<vtkImageData> make_image(glm::ivec3 dims, int vtk_type, int components = 1,
                                         glm::dvec3 spacing = {0.5, 1.25, 2.0},
                                         glm::dvec3 origin = {-3.0, 1.5, 10.0}) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(dims.x, dims.y, dims.z);
  image->SetSpacing(spacing.x, spacing.y, spacing.z);
  image->SetOrigin(origin.x, origin.y, origin.z);
  image->AllocateScalars(vtk_type, components);
  vtkDataArray* a = image->GetPointData()->GetScalars();
  for (vtkIdType n = 0; n < a->GetNumberOfTuples(); ++n)
    for (int c = 0; c < components; ++c) a->SetComponent(n, c, pattern(vtk_type, std::size_t(n), c));
  return image;
}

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

void write_vti(const std::string& path, vtkImageData* image) {
  auto w = vtkSmartPointer<vtkXMLImageDataWriter>::New();
  w->SetFileName(path.c_str());
  w->SetInputData(image);
  ASSERT_EQ(w->Write(), 1);
}
void write_legacy(const std::string& path, vtkImageData* image) {
  auto w = vtkSmartPointer<vtkStructuredPointsWriter>::New();
  w->SetFileName(path.c_str());
  w->SetInputData(image);
  w->SetFileTypeToBinary();
  ASSERT_EQ(w->Write(), 1);
}
void write_mha(const std::string& path, vtkImageData* image) {
  auto w = vtkSmartPointer<vtkMetaImageWriter>::New();
  w->SetFileName(path.c_str());
  w->SetCompression(false);
  w->SetInputData(image);
  w->Write();
  ASSERT_TRUE(std::filesystem::exists(path));
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}
std::string read_bytes(const std::string& path) {
  std::string s(std::filesystem::file_size(path), '\0');
  std::ifstream in(path, std::ios::binary);
  in.read(s.data(), std::streamsize(s.size()));
  return s;
}

template <class T>
std::string raw_bytes(const std::vector<T>& values, bool big_endian = false) {
  std::string s(values.size() * sizeof(T), '\0');
  std::memcpy(s.data(), values.data(), s.size());
  if (big_endian)
    for (std::size_t i = 0; i < s.size(); i += sizeof(T)) std::reverse(s.begin() + long(i), s.begin() + long(i + sizeof(T)));
  return s;
}

// ---- Round trips through the VTK writers -------------------------------------------------------

using Writer = void (*)(const std::string&, vtkImageData*);
struct Format {
  const char* ext;
  Writer write;
};
const Format kFormats[] = {{".vti", write_vti}, {".vtk", write_legacy}, {".mha", write_mha}};

TEST(Loaders, VtkWrittenFormatsRoundTripEveryTypeAndValue) {
  TempDir dir;
  const glm::ivec3 dims{5, 4, 3};
  for (const Format& f : kFormats)
    for (int type : {VTK_UNSIGNED_CHAR, VTK_UNSIGNED_SHORT, VTK_SHORT, VTK_FLOAT, VTK_DOUBLE}) {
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

// NIfTI (.nii and gzipped .nii.gz): dims, spacing (pixdim) and every value; the qform/sform
// orientation is not applied (docs/FORMATS.md), so the origin is not compared.
TEST(Loaders, NiftiRoundTripsPlainAndGzipped) {
  TempDir dir;
  const glm::ivec3 dims{5, 4, 3};
  for (const char* ext : {".nii", ".nii.gz"})
    for (int type : {VTK_UNSIGNED_CHAR, VTK_SHORT, VTK_FLOAT}) {
      SCOPED_TRACE(std::string(ext) + " type " + std::to_string(type));
      const std::string path = dir.file("v" + std::to_string(type) + ext);
      auto w = vtkSmartPointer<vtkNIFTIImageWriter>::New();
      w->SetFileName(path.c_str());
      w->SetInputData(make_image(dims, type));
      w->Write();
      ASSERT_TRUE(std::filesystem::exists(path));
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

  const double c = std::cos(0.3), s = std::sin(0.3);
  image->SetDirectionMatrix(c, -s, 0, s, c, 0, 0, 0, 1);
  write_vti(dir.file("rot.vti"), image);
  auto rotated = load_volume(dir.file("rot.vti"));
  ASSERT_FALSE(rotated.ok());
  EXPECT_EQ(rotated.error().code, ErrorCode::Unsupported);
  EXPECT_NE(rotated.error().message.find("rot.vti"), std::string::npos);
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

  const std::string rotated = "ObjectType = Image\nNDims = 3\nTransformMatrix = 0 1 0 -1 0 0 0 0 1\n"
                              "DimSize = 3 2 1\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n";
  write_bytes(dir.file("r.mha"), rotated + raw_bytes(values));
  auto r = load_volume(dir.file("r.mha"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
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

}  // namespace
}  // namespace vkvol
