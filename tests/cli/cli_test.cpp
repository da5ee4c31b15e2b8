// Drives the vkvol binary as a user would: exit status, the one-line error on stderr, and the files
// left behind.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"
#include "vkvol/image.h"
#include "vkvol/presets.h"

namespace vkvol {
namespace {

using test::run_vkvol;

namespace fs = std::filesystem;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream ss(text);
  for (std::string l; std::getline(ss, l);) {
    if (!l.empty()) out.push_back(l);
  }
  return out;
}

// The failure contract: the exit status, and stderr is exactly one "vkvol: error:" line.
void expect_failure(const test::CommandResult& r, int exit_code, const std::string& needle = "") {
  EXPECT_EQ(r.exit_code, exit_code) << r.err;
  const std::vector<std::string> err = lines(r.err);
  ASSERT_EQ(err.size(), 1u) << r.err;
  EXPECT_EQ(err[0].rfind("vkvol: error: ", 0), 0u) << err[0];
  if (!needle.empty()) {
    EXPECT_NE(err[0].find(needle), std::string::npos) << err[0];
  }
}

std::size_t entries_in(const fs::path& dir) {
  std::size_t n = 0;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) ++n;
  return n;
}

void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(Cli, HelpAndVersionExitZero) {
  const auto help = run_vkvol({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("vkvol render"), std::string::npos);
  // Every flag states its default: one "[default:" per flag line (wrapped lines carry it below).
  std::size_t flag_lines = 0, defaults = 0;
  for (const std::string& l : lines(help.out)) {
    if (l.rfind("  -", 0) == 0) ++flag_lines;
    if (l.find("[default:") != std::string::npos) ++defaults;
  }
  EXPECT_GT(flag_lines, 25u);
  EXPECT_EQ(defaults, flag_lines);

  EXPECT_EQ(run_vkvol({"-h"}).exit_code, 0);
  const auto render_help = run_vkvol({"render", "--help"});
  EXPECT_EQ(render_help.exit_code, 0);
  EXPECT_NE(render_help.out.find("--slices"), std::string::npos);
  const auto version = run_vkvol({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("vkvol ", 0), 0u);
}

TEST(Cli, MissingSubcommandPrintsHelpAndExitsTwo) {
  const auto r = run_vkvol({});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("vkvol render"), std::string::npos);
  EXPECT_TRUE(r.out.empty());
  expect_failure(run_vkvol({"paint"}), 2, "unknown command");
}

TEST(Cli, UsageErrorsExitTwo) {
  test::TempDir dir;
  const std::string out = dir.file("x.png");
  expect_failure(run_vkvol({"render", "--frobnicate", "-o", out}), 2, "--frobnicate");
  expect_failure(run_vkvol({"render", "-o", out, "--slices"}), 2, "missing value");
  expect_failure(run_vkvol({"render", "--slices", "12x", "-o", out}), 2, "--slices");
  expect_failure(run_vkvol({"render", "--slices", "0", "-o", out}), 2, "--slices");
  expect_failure(run_vkvol({"render", "--slices", "100000", "-o", out}), 2, "--slices");
  expect_failure(run_vkvol({"render", "--technique", "splatting", "-o", out}), 2, "splatting");
  expect_failure(run_vkvol({"render", "--precision", "64f", "-o", out}), 2, "--precision");
  expect_failure(run_vkvol({"render", "--camera-dir", "0,0", "-o", out}), 2, "--camera-dir");
  expect_failure(run_vkvol({"render", "--background", "0,0,0,2", "-o", out}), 2, "--background");
  expect_failure(run_vkvol({"render", "--volume", "demo:shell?n=16", "-o", dir.file("x.jpg")}), 2, "extension");
  expect_failure(run_vkvol({"render", "--volume", "demo:shell?n=16"}), 2, "-o");
  expect_failure(run_vkvol({"info"}), 2);
  expect_failure(run_vkvol({"info", "--devices", "--frob"}), 2, "--frob");
  EXPECT_EQ(entries_in(dir.path()), 0u);
}

TEST(Cli, BadSizeExitsTwo) {
  test::TempDir dir;
  for (const char* size : {"64", "0x64", "64x", "x64", "64x-1", "64x64x2", "99999x64", "axb"}) {
    expect_failure(run_vkvol({"render", "--size", size, "-o", dir.file("x.png")}), 2, "--size");
  }
  EXPECT_EQ(entries_in(dir.path()), 0u);
}

TEST(Cli, BadRawDims) {
  test::TempDir dir;
  const std::string raw = dir.file("v.raw");
  write_file(raw, std::string(10, '\0'));
  const std::string out = dir.file("x.png");
  expect_failure(run_vkvol({"render", "--volume", raw, "--raw-dims", "4,0,4", "--raw-type", "uint8", "-o", out}), 2,
                 "--raw-dims");
  expect_failure(run_vkvol({"render", "--volume", raw, "--raw-dims", "4,4", "--raw-type", "uint8", "-o", out}), 2,
                 "--raw-dims");
  expect_failure(run_vkvol({"info", raw, "--raw-dims", "4,4,2.5", "--raw-type", "uint8"}), 2, "--raw-dims");
  // Well-formed dims that do not match the file: a runtime failure of the loader.
  expect_failure(run_vkvol({"render", "--volume", raw, "--raw-dims", "4,4,4", "--raw-type", "uint8", "-o", out}), 1);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(entries_in(dir.path()), 1u);
}

TEST(Cli, MissingVolumeFileExitsOne) {
  test::TempDir dir;
  const std::string out = dir.file("x.png");
  expect_failure(run_vkvol({"render", "--volume", dir.file("missing.vti"), "-o", out}), 1, "missing.vti");
  expect_failure(run_vkvol({"info", dir.file("missing.vti")}), 1, "missing.vti");
  EXPECT_EQ(entries_in(dir.path()), 0u);
}

TEST(Cli, SceneErrorsExitOneAndNameTheKey) {
  test::TempDir dir;
  const std::string scene = dir.file("scene.json");
  const std::string out = dir.file("x.png");

  write_file(scene, R"({"volume": "demo:shell?n=16", "camera": {"fvo": 30}})");
  expect_failure(run_vkvol({"render", scene, "-o", out}), 1, "unknown key 'camera.fvo'");

  write_file(scene, R"({"volume": "demo:shell?n=16", "slices": "many"})");
  expect_failure(run_vkvol({"render", scene, "-o", out}), 1, "'slices'");

  write_file(scene, R"({"volume": "demo:shell?n=16", "slices": 99999})");
  expect_failure(run_vkvol({"render", scene, "-o", out}), 1, "'slices'");

  write_file(scene, R"({"volume": "demo:shell?n=16", "image": {"width": 64, "height": 64}, )");
  expect_failure(run_vkvol({"render", scene, "-o", out}), 1, "scene.json");

  expect_failure(run_vkvol({"render", dir.file("nope.json"), "-o", out}), 1, "nope.json");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(entries_in(dir.path()), 1u);  // just the scene
}

TEST(Cli, UnwritableOutputExitsOneBeforeRendering) {
  test::TempDir dir;
  write_file(dir.file("plain"), "not a directory");
  // Root ignores permissions, so use a missing directory and a parent that is a regular file.
  expect_failure(run_vkvol({"render", "--volume", "demo:shell?n=16", "-o", dir.file("missing/x.png")}), 1, "missing");
  expect_failure(run_vkvol({"render", "--volume", "demo:shell?n=16", "-o", dir.file("plain/x.exr")}), 1, "plain");
  EXPECT_EQ(entries_in(dir.path()), 1u);
}

TEST(Cli, InfoPrintsDims) {
  const auto r = run_vkvol({"info", "demo:shell?n=16"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("16x16x16"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("value range"), std::string::npos) << r.out;
}

// Needs the GPU engine and the demo volumes.
TEST(Cli, SmallRenderWritesPngAndExr) {
  test::TempDir dir;
  for (const char* name : {"x.png", "x.exr"}) {
    const std::string out = dir.file(name);
    const auto r = run_vkvol({"render", "--volume", "demo:cloud?n=32", "--size", "64x64", "--slices", "32", "-o", out});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(out)) << name;
    if (fs::exists(out)) {
      EXPECT_GT(fs::file_size(out), 0u);
    }
    EXPECT_NE(r.err.find("vkvol: rendered 64x64"), std::string::npos) << r.err;
  }
}

TEST(Cli, ReferenceRenderFromSceneWithRelativeOutput) {
  test::TempDir dir;
  const std::string scene = dir.file("scene.json");
  write_file(scene, R"({"volume": "demo:shell?n=16", "image": {"width": 24, "height": 16},
                        "output": "out.exr", "camera": {"projection": "orthographic"}})");
  const auto r = run_vkvol({"render", scene, "--reference", "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // --quiet
  EXPECT_TRUE(fs::exists(dir.file("out.exr")));
}

TEST(Cli, PathTraceRendersMultipleScatteringAndSaysItsNoise) {
  test::TempDir dir;
  const std::string out = dir.file("traced.exr");
  const auto r = run_vkvol({"render", "--volume", "demo:cloud?n=16", "--size", "8x8", "--path-trace", "8", "-o", out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("8 paths per pixel (estimated noise "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("multiple scattering on the CPU"), std::string::npos) << r.err;
  const auto image = read_exr(out);
  ASSERT_TRUE(image) << image.error().message;
  EXPECT_TRUE(image->all_finite());
}

// --reference-light-rays reaches the reference, and says what it built: a coarser light grid
// shadows differently (shadow edges march, but a grid this coarse misses whole features), and 0
// follows the data (two rays per pixel of a 128² image here: more than the 192 floor).
TEST(Cli, ReferenceLightRaysChangeTheShadows) {
  test::TempDir dir;
  auto render = [&](const std::string& rays, const std::string& size, std::string& err) {
    const std::string out = dir.file("rays" + rays + "_" + size + ".exr");
    const auto r = run_vkvol({"render", "--volume", "demo:shell?n=16", "--technique", "half-angle", "--size", size,
                              "--reference", "--reference-light-rays", rays, "-o", out});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    err = r.err;
    return read_exr(out);
  };
  std::string err;
  const auto coarse = render("4", "16x16", err);
  EXPECT_NE(err.find("reference light grid 4 x 4 rays"), std::string::npos) << err;
  const auto fine = render("192", "16x16", err);
  EXPECT_NE(err.find("reference light grid 192 x 192 rays"), std::string::npos) << err;
  ASSERT_TRUE(coarse && fine);
  EXPECT_GT(compare_images(*coarse, *fine).relative_rmse, 1e-3);
  const auto tied = render("0", "128x128", err);
  ASSERT_TRUE(tied);
  const std::size_t at = err.find("reference light grid ");
  ASSERT_NE(at, std::string::npos) << err;
  EXPECT_GT(std::stoi(err.substr(at + 21)), 192) << err;
}

TEST(Cli, FlagsOverrideTheScene) {
  test::TempDir dir;
  const std::string scene = dir.file("scene.json");
  write_file(scene, R"({"volume": "demo:missing-demo", "output": "scene_out.exr",
                        "image": {"width": 16, "height": 16}})");
  const auto r = run_vkvol({"render", scene, "--volume", "demo:shell?n=16", "--reference", "--size", "8x8", "--quiet",
                        "-o", dir.file("flag_out.exr")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.file("flag_out.exr")));
  EXPECT_FALSE(fs::exists(dir.file("scene_out.exr")));
}

// Needs a Vulkan loader; runs on lavapipe.
TEST(Cli, UnknownDeviceExitsOne) {
  test::TempDir dir;
  const std::string out = dir.file("x.png");
  expect_failure(run_vkvol({"render", "--quiet", "--device", "no-such-gpu", "--volume", "demo:shell?n=16", "--size",
                        "8x8", "-o", out}),
                 1, "no-such-gpu");
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, ValidatedRenderSucceeds) {
  test::TempDir dir;
  const std::string out = dir.file("x.png");
  const auto r = run_vkvol({"render", "--validate", "--volume", "demo:shell?n=16", "--size", "32x32", "--slices", "16",
                        "-o", out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("validation"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace
}  // namespace vkvol

namespace vkvol {
namespace {

// `vkvol presets` lists every preset; `vkvol info` says how the values are distributed and which
// transfer function a render would choose.
TEST(Cli, PresetsAndTheDistributionOfAVolume) {
  const auto p = test::run_vkvol({"presets"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  for (const Preset& preset : presets())
    EXPECT_NE(p.out.find(std::string(preset.name) + " "), std::string::npos) << preset.name;
  EXPECT_EQ(test::run_vkvol({"presets", "extra"}).exit_code, 2);
  const auto i = test::run_vkvol({"info", "demo:shell?n=24"});
  ASSERT_EQ(i.exit_code, 0) << i.err;
  for (const char* line : {"percentiles:  1%:", "mode:", "histogram:    |", "default tf:   auto: "})
    EXPECT_NE(i.out.find(line), std::string::npos) << line << " in\n" << i.out;
}

// --crop-voxels and --clip reach the plan (--explain names them) and the image: the cropped
// render covers fewer pixels.
TEST(Cli, CropAndClipShapeTheImage) {
  test::TempDir dir;
  const std::string whole = dir.file("whole.exr"), cut = dir.file("cut.exr");
  // A fixed camera (a fitted one would frame the cropped part) and a clear background.
  const std::vector<std::string> base = {"render", "--quiet", "--volume", "demo:shell?n=24", "--size", "32x32",
                                         "--slices", "32", "--camera-pos", "0,0,5", "--camera-target", "0,0,0",
                                         "--background", "0,0,0,0"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return test::run_vkvol(a);
  };
  ASSERT_EQ(with({"-o", whole}).exit_code, 0);
  const auto r = with({"--crop-voxels", "0,11,0,23,0,23", "--clip", "0,1,0,0", "--explain", "-o", cut});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("term clipping: on (the crop box and 1 clip plane cut every slice polygon)"), std::string::npos)
      << r.out;
  auto covered = [](const Image& image) {
    int n = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) n += image.pixel(x, y).a > 0.05f;
    return n;
  };
  const auto a = read_exr(whole), b = read_exr(cut);
  ASSERT_TRUE(a.ok() && b.ok());
  std::printf("[measured] covered pixels: %d whole, %d cropped and clipped\n", covered(*a), covered(*b));
  EXPECT_LT(covered(*b), covered(*a) / 3) << "a quarter of the shell is kept";
  EXPECT_GT(covered(*b), covered(*a) / 6);
}

// --surface gives a preset or the default surfaces: the plan keeps the term and its gradient
// volume only then.
TEST(Cli, SurfaceFlagTurnsOnSurfaceShading) {
  const std::vector<std::string> base = {"render", "--volume", "demo:shell?n=24", "--size", "32x32", "--explain-only"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return test::run_vkvol(a);
  };
  const auto plain = with({});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_NE(plain.out.find("term surface shading: off"), std::string::npos) << plain.out;
  EXPECT_EQ(plain.out.find("buffer gradient volume"), std::string::npos);
  const auto shaded = with({"--surface", "0.6,0.1,2"});
  ASSERT_EQ(shaded.exit_code, 0) << shaded.err;
  EXPECT_NE(shaded.out.find("term surface shading: on"), std::string::npos) << shaded.out;
  EXPECT_NE(shaded.out.find("buffer gradient volume"), std::string::npos) << shaded.out;
}

}  // namespace
}  // namespace vkvol
