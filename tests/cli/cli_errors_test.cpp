// Every error path of the CLI, as a table: each row is a command that must fail with the
// documented exit status (docs/TESTING.md: 1 runtime failure, 2 usage error, 3 no Vulkan
// device), exactly one "vkvol: error:" line on stderr naming what went wrong, in printable
// characters only, and no output file left behind (no temporary either: the directory holds only
// what the row created). The rows after "hostile input" are the reproductions of the probe that
// found them; each failed differently before (a crash, a hang, exit 0, a wrong message).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sys/stat.h>
#include <sstream>
#include <string>
#include <vector>

#include <zlib.h>

#include "test_support.h"
#include "vkvol/engine.h"

namespace vkvol {
namespace {

namespace fs = std::filesystem;

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Bytes no decompressor accepts for long: a fixed pseudo-random sequence.
std::string garbage(std::size_t n) {
  std::string out(n, '\0');
  std::uint32_t x = 2463534242u;
  for (char& c : out) {
    x ^= x << 13, x ^= x >> 17, x ^= x << 5;
    c = char(x & 0xFF);
  }
  return out;
}

// A zlib stream of `bytes`.
std::string deflated(const std::string& bytes) {
  uLongf size = compressBound(uLong(bytes.size()));
  std::string out(size, '\0');
  compress(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(bytes.data()), uLong(bytes.size()));
  out.resize(size);
  return out;
}

std::string mha_header(const std::string& dims, const std::string& extra, const std::string& data_file = "LOCAL") {
  return "ObjectType = Image\nNDims = 3\nDimSize = " + dims + "\nElementType = MET_UCHAR\n" + extra +
         "ElementDataFile = " + data_file + "\n";
}

std::string legacy_vtk_header(const std::string& dims, long long points) {
  return "# vtk DataFile Version 3.0\nhostile\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS " + dims +
         "\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA " + std::to_string(points) +
         "\nSCALARS s float 1\nLOOKUP_TABLE default\n";
}

void make_fifo(const fs::path& path) { ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0) << path; }

struct ErrorCase {
  const char* name;
  // Writes the row's inputs into `dir` and returns the arguments after `vkvol`. {out} is the
  // output path (in dir), substituted before running.
  std::function<std::vector<std::string>(const fs::path& dir)> setup;
  int exit_code;
  const char* needle;     // must appear in the error line
  const char* shell = "";  // prefix run by /bin/sh before vkvol (limits)
};

DeviceInfo first_device() {
  static const DeviceInfo info = [] {
    auto devices = Engine::list_devices();
    DeviceInfo d;
    d.max_image_dimension_3d = d.max_image_array_layers = 2048;
    return devices.ok() && !devices->empty() ? devices->front() : d;
  }();
  return info;
}

const std::string kDemo = "demo:shell?n=16";
const std::string kNrrdHeader = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n\n";

std::vector<ErrorCase> cases() {
  using Args = std::vector<std::string>;
  return {
      {"MissingVolumeFile", [](const fs::path& d) { return Args{"render", "--volume", (d / "nope.nrrd").string(), "-o", "{out}"}; }, 1, "nope.nrrd"},
      {"VolumeIsADirectory", [](const fs::path& d) { fs::create_directory(d / "dir.vti"); return Args{"render", "--volume", (d / "dir.vti").string(), "-o", "{out}"}; }, 1, "dir.vti"},
      {"MissingTransferFunction", [](const fs::path& d) { return Args{"render", "--volume", kDemo, "--tf", (d / "tf.json").string(), "-o", "{out}"}; }, 1, "tf.json"},
      {"RawSizeMismatch", [](const fs::path& d) { write_file(d / "v.raw", std::string(63, '\1')); return Args{"render", "--volume", (d / "v.raw").string(), "--raw-dims", "4,4,4", "--raw-type", "uint8", "-o", "{out}"}; }, 1, "expected 64"},
      {"RawWrongType", [](const fs::path& d) { write_file(d / "v.raw", std::string(64, '\1')); return Args{"render", "--volume", (d / "v.raw").string(), "--raw-dims", "4,4,4", "--raw-type", "uint128", "-o", "{out}"}; }, 2, "uint128"},
      {"RawNegativeDims", [](const fs::path& d) { write_file(d / "v.raw", std::string(64, '\1')); return Args{"render", "--volume", (d / "v.raw").string(), "--raw-dims", "4,-4,4", "--raw-type", "uint8", "-o", "{out}"}; }, 2, "--raw-dims"},
      {"RawWithoutDims", [](const fs::path& d) { write_file(d / "v.raw", std::string(64, '\1')); return Args{"render", "--volume", (d / "v.raw").string(), "-o", "{out}"}; }, 1, "v.raw"},
      {"TruncatedNrrd", [](const fs::path& d) { write_file(d / "t.nrrd", kNrrdHeader + "0123456789"); return Args{"render", "--volume", (d / "t.nrrd").string(), "-o", "{out}"}; }, 1, "truncated"},
      {"CorruptNrrdHeader", [](const fs::path& d) { write_file(d / "c.nrrd", "NRRD0004\ndimension: 3\nsizes: 4 -4 4\ntype: uchar\nencoding: raw\n\n"); return Args{"render", "--volume", (d / "c.nrrd").string(), "-o", "{out}"}; }, 1, "sizes"},
      {"TruncatedMha", [](const fs::path& d) { write_file(d / "t.mha", "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n0123456789"); return Args{"render", "--volume", (d / "t.mha").string(), "-o", "{out}"}; }, 1, "t.mha"},
      {"TruncatedVti", [](const fs::path& d) { write_file(d / "t.vti", "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\">\n<ImageData WholeExtent=\"0 3 0 3 0 3\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n<Piece Extent=\"0 3 0 3 0 3\">\n<PointData Scalars=\"s\">\n<DataArray type=\"UInt8\" Name=\"s\" format=\"ascii\">\n1 2 3"); return Args{"render", "--volume", (d / "t.vti").string(), "-o", "{out}"}; }, 1, "t.vti"},
      {"GarbageVti", [](const fs::path& d) { write_file(d / "g.vti", std::string("\x89\x01garbage\0\xff", 11)); return Args{"render", "--volume", (d / "g.vti").string(), "-o", "{out}"}; }, 1, "g.vti"},
      {"UnknownSceneKey", [](const fs::path& d) { write_file(d / "s.json", R"({"volume": "demo:shell?n=16", "slcies": 3})"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "unknown key 'slcies'"},
      {"WrongSceneValueType", [](const fs::path& d) { write_file(d / "s.json", R"({"volume": "demo:shell?n=16", "image": {"width": "wide"}})"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "'image.width' must be an integer"},
      {"SceneSlicesOutOfRange", [](const fs::path& d) { write_file(d / "s.json", R"({"volume": "demo:shell?n=16", "slices": 0})"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "'slices' must be in [1, 16384]"},
      {"FlagSlicesOutOfRange", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--slices", "16385", "-o", "{out}"}; }, 2, "--slices"},
      {"SceneNotJson", [](const fs::path& d) { write_file(d / "s.json", "{\"volume\": \n\x01"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "invalid JSON"},
      {"OutputDirectoryMissing", [](const fs::path& d) { return Args{"render", "--volume", kDemo, "-o", (d / "no/such/x.png").string()}; }, 1, "does not exist"},
      {"OutputParentIsAFile", [](const fs::path& d) { write_file(d / "file", "x"); return Args{"render", "--volume", kDemo, "-o", (d / "file/x.exr").string()}; }, 1, "not a directory"},
      {"OutputIsADirectory", [](const fs::path& d) { fs::create_directory(d / "o.png"); return Args{"render", "--volume", kDemo, "-o", (d / "o.png").string()}; }, 1, "is a directory"},
      {"ErrorTargetZero", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--error", "0", "-o", "{out}"}; }, 2, "--error"},
      {"ErrorTargetNegative", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--error", "-1", "-o", "{out}"}; }, 2, "--error"},
      {"ErrorTargetNotANumber", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--error", "x", "-o", "{out}"}; }, 2, "--error"},
      {"ErrorTargetWithSlices", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--error", "0.01", "--slices", "10", "-o", "{out}"}; }, 2, "--slices"},
      {"ErrorTargetWithSampleDistance", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--sample-distance", "0.1", "--error", "0.01", "-o", "{out}"}; }, 2, "--sample-distance"},
      {"BenchErrorTargetsWithSlicesAxis", [](const fs::path&) { return Args{"bench", "--error-targets", "0.05", "--sweep", "slices=8", "--out", "{dir}/b"}; }, 2, "--error-targets"},
      {"TerminationOpacityZero", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--termination-opacity", "0", "-o", "{out}"}; }, 2, "--termination-opacity"},
      {"TerminationOpacityAboveOne", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--termination-opacity", "1.5", "-o", "{out}"}; }, 2, "--termination-opacity"},
      {"TerminationOpacityNotANumber", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--termination-opacity", "x", "-o", "{out}"}; }, 2, "--termination-opacity"},
      {"SceneTerminationOpacityAboveOne", [](const fs::path& d) { write_file(d / "s.json", R"({"volume": "demo:shell?n=16", "termination_opacity": 1.5})"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "termination_opacity"},
      {"SupersampleZero", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--supersample", "0", "-o", "{out}"}; }, 2, "--supersample"},
      {"SupersampleAboveEight", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--supersample", "9", "-o", "{out}"}; }, 2, "--supersample"},
      {"SceneSupersampleNotAnInteger", [](const fs::path& d) { write_file(d / "s.json", R"({"volume": "demo:shell?n=16", "supersample": 1.5})"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "supersample"},
      {"SupersampledImageTooLarge", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--size", "4096x4096", "--supersample", "8", "-o", "{out}"}; }, 1, "supersampled image"},
      {"CropWrongCount", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--crop", "0,1,0,1", "-o", "{out}"}; }, 2, "--crop"},
      {"CropEmptyRange", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--crop", "0,1,1,0,0,1", "-o", "{out}"}; }, 2, "low to high"},
      {"CropVoxelsNotANumber", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--crop-voxels", "0,1,0,1,0,x", "-o", "{out}"}; }, 2, "--crop-voxels"},
      {"ClipZeroNormal", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--clip", "0,0,0,1", "-o", "{out}"}; }, 2, "must not be zero"},
      {"ClipSevenPlanes", [](const fs::path&) {
         Args a{"render", "--volume", kDemo, "-o", "{out}"};
         for (int i = 0; i < 7; ++i) a.insert(a.end(), {"--clip", "1,0,0," + std::to_string(i)});
         return a; }, 2, "at most 6"},
      {"SceneCropAndCropVoxels", [](const fs::path& d) { write_file(d / "s.json", R"({"volume": "demo:shell?n=16", "crop": [0, 1, 0, 1, 0, 1], "crop_voxels": [0, 4, 0, 4, 0, 4]})"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "one crop box"},
      {"SceneClipPlaneZeroNormal", [](const fs::path& d) { write_file(d / "s.json", R"({"volume": "demo:shell?n=16", "clip_planes": [[0, 0, 0, 1]]})"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "'clip_planes[0]' needs a non-zero normal"},
      {"SceneCropEmptyRange", [](const fs::path& d) { write_file(d / "s.json", R"({"volume": "demo:shell?n=16", "crop": [0, 1, 0, 1, 1, 1]})"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "min < max"},
      {"SurfaceWeightAboveOne", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--surface", "2", "-o", "{out}"}; }, 2, "--surface"},
      {"SurfaceTwoNumbers", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--surface", "0.5,1", "-o", "{out}"}; }, 2, "W,LOW,HIGH"},
      {"SurfaceRampBackwards", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--surface", "0.5,2,1", "-o", "{out}"}; }, 2, "LOW <= HIGH"},
      {"OutputBadExtension", [](const fs::path&) { return Args{"render", "--volume", kDemo, "-o", "{dir}/x.tiff"}; }, 2, "extension"},
      // Disk full: a 16 KiB file-size limit (ulimit -f counts 512-byte blocks in dash, 1 KiB in
      // bash; either is far below a 256x256 image).
      {"DiskFullExr", [](const fs::path&) { return Args{"render", "--quiet", "--volume", kDemo, "--size", "256x256", "--slices", "8", "--exr-float", "-o", "{out_exr}"}; }, 1, "cannot write", "ulimit -f 16;"},
      {"DiskFullPng", [](const fs::path&) { return Args{"render", "--quiet", "--volume", kDemo, "--size", "256x256", "--slices", "8", "-o", "{out}"}; }, 1, "cannot write", "ulimit -f 16;"},

      // ---- hostile input: degenerate cameras (a NaN became an index: segfault) ----
      {"OrthoHeightHuge", [](const fs::path& d) { write_file(d / "o.json", R"({"volume":"demo:shell?n=16","camera":{"projection":"orthographic","ortho_height":1e20}})"); return Args{"render", (d / "o.json").string(), "--quiet", "--size", "128x128", "--slices", "64", "-o", "{out_exr}"}; }, 1, "ortho_height"},
      {"OrthoHeightTiny", [](const fs::path& d) { write_file(d / "o.json", R"({"volume":"demo:shell?n=16","camera":{"projection":"orthographic","ortho_height":1e-300}})"); return Args{"render", (d / "o.json").string(), "--quiet", "--size", "128x128", "--slices", "64", "-o", "{out_exr}"}; }, 1, "ortho_height"},
      {"OrthoHeightHugeExplainOnly", [](const fs::path& d) { write_file(d / "o.json", R"({"volume":"demo:shell?n=16","camera":{"projection":"orthographic","ortho_height":1e20}})"); return Args{"render", (d / "o.json").string(), "--quiet", "--explain-only"}; }, 1, "ortho_height"},
      {"CameraFarAway", [](const fs::path&) { return Args{"render", "--quiet", "--volume", kDemo, "--camera-pos", "0,0,1e12", "-o", "{out}"}; }, 1, "camera"},
      // ---- compressed payloads that are not what they claim (loaded with exit 0 before) ----
      {"CompressedMhaSizeZero", [](const fs::path& d) { write_file(d / "e.mha", mha_header("16 16 16", "CompressedData = True\nCompressedDataSize = 0\n")); return Args{"info", (d / "e.mha").string()}; }, 1, "CompressedDataSize"},
      {"CompressedMhaGarbage", [](const fs::path& d) { write_file(d / "g.mha", mha_header("16 16 16", "CompressedData = True\n") + garbage(3000)); return Args{"info", (d / "g.mha").string()}; }, 1, "corrupt compressed data"},
      {"CompressedMhaTruncated", [](const fs::path& d) { const std::string z = deflated(garbage(32768)); write_file(d / "t.mha", mha_header("32 32 32", "CompressedData = True\n") + z.substr(0, z.size() / 2)); return Args{"info", (d / "t.mha").string()}; }, 1, "compressed data"},
      {"CompressedMhaShortStream", [](const fs::path& d) { write_file(d / "s.mha", mha_header("32 32 32", "CompressedData = True\n") + deflated(garbage(4096))); return Args{"info", (d / "s.mha").string()}; }, 1, "ends after 4096"},
      {"CompressedMhaMissingPayload", [](const fs::path& d) { write_file(d / "m.mha", mha_header("16 16 16", "CompressedData = True\n")); return Args{"info", (d / "m.mha").string()}; }, 1, "compressed data"},
      {"GzipNrrdGarbageClaiming4GiB", [](const fs::path& d) { write_file(d / "g.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1024 1024 4096\nencoding: gzip\n\n" + garbage(2000)); return Args{"info", (d / "g.nrrd").string()}; }, 1, "1032:1"},
      {"GzipNrrdGarbage", [](const fs::path& d) { write_file(d / "g.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8 8\nencoding: gzip\n\n" + garbage(2000)); return Args{"info", (d / "g.nrrd").string()}; }, 1, "corrupt compressed data"},
      // ---- tiny files that declare huge volumes (gigabytes allocated before failing) ----
      {"LegacyVtkClaims1024Cubed", [](const fs::path& d) { write_file(d / "h.vtk", legacy_vtk_header("1024 1024 1024", 1ll << 30) + garbage(20)); return Args{"info", (d / "h.vtk").string()}; }, 1, "truncated data, expected 1073741824 values"},
      {"LegacyVtkClaims2048x2048x1024", [](const fs::path& d) { write_file(d / "h.vtk", legacy_vtk_header("2048 2048 1024", 1ll << 32) + garbage(20)); return Args{"info", (d / "h.vtk").string()}; }, 1, "truncated data, expected 4294967296 values"},
      {"VtiClaims1024Cubed", [](const fs::path& d) { write_file(d / "h.vti", "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\">\n<ImageData WholeExtent=\"0 1023 0 1023 0 1023\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n<Piece Extent=\"0 1023 0 1023 0 1023\">\n<PointData Scalars=\"s\">\n<DataArray type=\"Float32\" Name=\"s\" format=\"ascii\">\n1 2 3\n</DataArray></PointData></Piece></ImageData></VTKFile>\n"); return Args{"info", (d / "h.vti").string()}; }, 1, "cannot hold its extent"},
      {"CompressedMha1024CubedGarbage", [](const fs::path& d) { write_file(d / "h.mha", mha_header("1024 1024 1024", "CompressedData = True\n") + garbage(1 << 20)); return Args{"info", (d / "h.mha").string()}; }, 1, "corrupt compressed data"},
      {"MhaDataFileIsDevZero", [](const fs::path& d) { write_file(d / "z.mha", mha_header("1024 1024 1024", "", "/dev/zero")); return Args{"info", (d / "z.mha").string()}; }, 1, "character device", "timeout 60"},
      {"VolumeIsDevZero", [](const fs::path&) { return Args{"render", "--volume", "/dev/zero", "-o", "{out}"}; }, 1, "character device", "timeout 60"},
      {"SceneIsDevZero", [](const fs::path& d) { fs::create_symlink("/dev/zero", d / "z.json"); return Args{"render", (d / "z.json").string(), "-o", "{out}"}; }, 1, "character device", "timeout 60"},
      {"PositionalIsNeitherSceneNorVolume", [](const fs::path&) { return Args{"render", "/dev/zero", "-o", "{out}"}; }, 2, "neither a scene"},
      {"SceneOverTheJsonLimit", [](const fs::path& d) { write_file(d / "big.json", "{\"volume\": \"demo:shell?n=16\"" + std::string(17u << 20, ' ') + "}"); return Args{"render", (d / "big.json").string(), "-o", "{out}"}; }, 1, "over the limit"},
      {"TransferFunctionIsDevZero", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--tf", "/dev/zero", "-o", "{out}"}; }, 1, "character device", "timeout 60"},
      // ---- FIFOs (blocked forever before) ----
      {"MhaDataFileIsAFifo", [](const fs::path& d) { make_fifo(d / "data.raw"); write_file(d / "f.mha", mha_header("4 4 4", "", "data.raw")); return Args{"info", (d / "f.mha").string()}; }, 1, "FIFO", "timeout 60"},
      {"NrrdDataFileIsAFifo", [](const fs::path& d) { make_fifo(d / "data.raw"); write_file(d / "f.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\ndata file: data.raw\n"); return Args{"info", (d / "f.nhdr").string()}; }, 1, "FIFO", "timeout 60"},
      {"VolumeIsAFifo", [](const fs::path& d) { make_fifo(d / "v.mha"); return Args{"render", "--volume", (d / "v.mha").string(), "-o", "{out}"}; }, 1, "FIFO", "timeout 60"},
      {"SceneIsAFifo", [](const fs::path& d) { make_fifo(d / "s.json"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "FIFO", "timeout 60"},
      // ---- no Vulkan driver (raw source text before) ----
      {"NoVulkanDriverListDevices", [](const fs::path&) { return Args{"info", "--devices"}; }, 3, "no Vulkan driver found", "VK_ICD_FILENAMES=/nonexistent VK_DRIVER_FILES=/nonexistent"},
      {"NoVulkanDriverRender", [](const fs::path&) { return Args{"render", "--quiet", "--volume", kDemo, "-o", "{out}"}; }, 3, "--reference", "VK_ICD_FILENAMES=/nonexistent VK_DRIVER_FILES=/nonexistent"},
      // ---- loose parsing and wrong messages ----
      {"DuplicateSceneKey", [](const fs::path& d) { write_file(d / "s.json", R"({"volume": "demo:shell?n=16", "slices": 8, "slices": 9})"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "'slices' appears twice"},
      {"DuplicateNestedKey", [](const fs::path& d) { write_file(d / "s.json", R"({"volume": "demo:shell?n=16", "camera": {"fov_deg": 20, "fov_deg": 40}})"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "'fov_deg' appears twice"},
      {"DuplicateTransferFunctionKey", [](const fs::path& d) { write_file(d / "tf.json", R"({"points": [], "points": []})"); return Args{"render", "--volume", kDemo, "--tf", (d / "tf.json").string(), "-o", "{out}"}; }, 1, "appears twice"},
      {"NulByteInScene", [](const fs::path& d) { write_file(d / "s.json", std::string(R"({"volume": "demo:shell?n=16"})") + '\0' + R"({"slices": 0})"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "NUL"},
      {"ControlCharactersInKeyAreEscaped", [](const fs::path& d) { write_file(d / "s.json", "{\"volume\": \"demo:shell?n=16\", \"sl\\u001b[31mices\\r\": 8}"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "\\x1b[31mices\\x0d"},
      {"RawControlCharactersInScene", [](const fs::path& d) { write_file(d / "s.json", "{\"volume\": \"demo:shell?n=16\", \"sl\x1b[31mices\r\": 8}"); return Args{"render", (d / "s.json").string(), "-o", "{out}"}; }, 1, "invalid JSON"},
      {"SceneIsADirectory", [](const fs::path& d) { fs::create_directory(d / "scene.json"); return Args{"render", (d / "scene.json").string(), "-o", "{out}"}; }, 1, "is a directory"},
      {"AxisAlignedStackOverTheLayerLimit", [](const fs::path& d) {
         const std::uint32_t n = first_device().max_image_array_layers + 1;
         write_file(d / "tall.raw", std::string(n, '\1'));
         return Args{"render", "--quiet", "--volume", (d / "tall.raw").string(), "--raw-dims", "1,1," + std::to_string(n), "--raw-type", "uint8", "--technique", "axis-aligned", "--camera-dir", "0,0,-1", "--size", "32x32", "-o", "{out}"}; }, 1, "array layers"},
      {"RawDimsInExponentForm", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--raw-dims", "1e3,1,1", "-o", "{out}"}; }, 2, "--raw-dims"},
      {"DeviceEmpty", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--device", "", "-o", "{out}"}; }, 2, "--device"},
      {"LightIntensityHugeInScene", [](const fs::path& d) { write_file(d / "s.json", R"({"volume": "demo:shell?n=16", "technique": "half-angle", "lights": [{"intensity": 1e308}]})"); return Args{"render", "--quiet", (d / "s.json").string(), "-o", "{out}"}; }, 1, "lights[0].intensity"},
      {"BackgroundHugeInScene", [](const fs::path& d) { write_file(d / "s.json", R"({"volume": "demo:shell?n=16", "background": [1e308, 0, 0, 1]})"); return Args{"render", "--quiet", (d / "s.json").string(), "-o", "{out}"}; }, 1, "background"},
      {"LightIntensityHugeFlag", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--technique", "half-angle", "--light-intensity", "1e308", "-o", "{out}"}; }, 2, "--light-intensity"},
      // ---- the path tracer ----
      {"IndirectModelUnknown", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--indirect", "diffusion", "-o", "{out}"}; }, 2, "--indirect"},
      {"ReferenceLightRaysOne", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--reference", "--reference-light-rays", "1", "-o", "{out}"}; }, 2, "--reference-light-rays"},
      {"PathDepthWithoutPathTrace", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--path-depth", "2", "-o", "{out}"}; }, 2, "--path-depth needs --path-trace"},
      {"PathTraceWithReference", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--path-trace", "4", "--reference", "-o", "{out}"}; }, 2, "excludes --reference"},
      {"PathTraceOneSample", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--path-trace", "1", "-o", "{out}"}; }, 2, "--path-trace"},
      {"PathTraceSurfaceShading", [](const fs::path&) { return Args{"render", "--quiet", "--volume", kDemo, "--path-trace", "2", "--surface", "0.5", "--size", "8x8", "-o", "{out}"}; }, 1, "surface weight to 0"},
      {"BackgroundHugeFlag", [](const fs::path&) { return Args{"render", "--volume", kDemo, "--background", "1e308,0,0,1", "-o", "{out}"}; }, 2, "--background"},
  };
}

class CliErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(CliErrors, OneLineDocumentedExitNoOutput) {
  const ErrorCase& c = GetParam();
  test::TempDir dir;
  std::vector<std::string> args = c.setup(dir.path());
  std::vector<fs::path> before;
  for (const auto& e : fs::directory_iterator(dir.path())) before.push_back(e.path());
  std::string line = std::string(c.shell) + " " + test::shell_quote(test::cli_path());
  for (std::string a : args) {
    if (a == "{out}") a = dir.file("out.png");
    if (a == "{out_exr}") a = dir.file("out.exr");
    if (a.rfind("{dir}", 0) == 0) a = dir.path().string() + a.substr(5);
    line += " " + test::shell_quote(a);
  }
  const test::CommandResult r = test::run_command(line);
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  std::vector<std::string> err;
  std::istringstream ss(r.err);
  for (std::string l; std::getline(ss, l);)
    if (!l.empty()) err.push_back(l);
  ASSERT_EQ(err.size(), 1u) << r.err;
  EXPECT_EQ(err[0].rfind("vkvol: error: ", 0), 0u) << err[0];
  EXPECT_NE(err[0].find(c.needle), std::string::npos) << err[0];
  for (char ch : r.err)
    EXPECT_TRUE(ch == '\n' || static_cast<unsigned char>(ch) >= 0x20) << "control character in: " << r.err;
  std::vector<fs::path> after;
  for (const auto& e : fs::directory_iterator(dir.path())) after.push_back(e.path());
  EXPECT_EQ(after.size(), before.size()) << "a file was left behind";
  EXPECT_FALSE(fs::exists(dir.file("out.png")));
  EXPECT_FALSE(fs::exists(dir.file("out.exr")));
}

INSTANTIATE_TEST_SUITE_P(Table, CliErrors, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<ErrorCase>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace vkvol
