// Every error path of the CLI, as a table: each row is a command that must fail with the
// documented exit status (docs/TESTING.md: 1 runtime failure, 2 usage error), exactly one
// "vkvol: error:" line on stderr naming what went wrong, and no output file left behind (no
// temporary either: the directory holds only what the row created).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"
#include "vkvol/engine.h"

namespace vkvol {
namespace {

namespace fs = std::filesystem;

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string quote(const std::string& a) {
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct ErrorCase {
  const char* name;
  // Writes the row's inputs into `dir` and returns the arguments after `vkvol`. {out} is the
  // output path (in dir), substituted before running.
  std::function<std::vector<std::string>(const fs::path& dir)> setup;
  int exit_code;
  const char* needle;     // must appear in the error line
  const char* shell = "";  // prefix run by /bin/sh before vkvol (limits)
};

std::uint32_t max_3d() {
  static const std::uint32_t limit = [] {
    auto devices = Engine::list_devices();
    return devices.ok() && !devices->empty() ? devices->front().max_image_dimension_3d : 2048u;
  }();
  return limit;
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
      {"VolumeOverThe3DImageLimit", [](const fs::path& d) {
         const std::uint32_t n = max_3d() + 1;
         write_file(d / "wide.raw", std::string(n, '\1'));
         return Args{"render", "--quiet", "--volume", (d / "wide.raw").string(), "--raw-dims", std::to_string(n) + ",1,1", "--raw-type", "uint8", "-o", "{out}"}; }, 1, "limit"},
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
      {"OutputBadExtension", [](const fs::path&) { return Args{"render", "--volume", kDemo, "-o", "{dir}/x.tiff"}; }, 2, "extension"},
      // Disk full: a 16 KiB file-size limit (ulimit -f counts 512-byte blocks in dash, 1 KiB in
      // bash; either is far below a 256x256 image).
      {"DiskFullExr", [](const fs::path&) { return Args{"render", "--quiet", "--volume", kDemo, "--size", "256x256", "--slices", "8", "--exr-float", "-o", "{out_exr}"}; }, 1, "cannot write", "ulimit -f 16;"},
      {"DiskFullPng", [](const fs::path&) { return Args{"render", "--quiet", "--volume", kDemo, "--size", "256x256", "--slices", "8", "-o", "{out}"}; }, 1, "cannot write", "ulimit -f 16;"},
  };
}

class CliErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(CliErrors, OneLineDocumentedExitNoOutput) {
  const ErrorCase& c = GetParam();
  test::TempDir dir;
  std::vector<std::string> args = c.setup(dir.path());
  std::vector<fs::path> before;
  for (const auto& e : fs::directory_iterator(dir.path())) before.push_back(e.path());
  std::string line = std::string(c.shell) + " " + quote(VKVOL_CLI_PATH);
  for (std::string a : args) {
    if (a == "{out}") a = dir.file("out.png");
    if (a == "{out_exr}") a = dir.file("out.exr");
    if (a.rfind("{dir}", 0) == 0) a = dir.path().string() + a.substr(5);
    line += " " + quote(a);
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
