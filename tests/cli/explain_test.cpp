// `vkvol render --explain`: the render plan on stdout (passes, terms and why, buffers, device
// memory, slices after skipping), with and without rendering.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

#include "test_support.h"

namespace vkvol {
namespace {

using test::run_vkvol;

namespace fs = std::filesystem;

std::string wax_scene() { return std::string(VKVOL_SOURCE_DIR) + "/scenes/wax.json"; }

void expect_has(const std::string& text, const std::string& needle) {
  EXPECT_NE(text.find(needle), std::string::npos) << "missing \"" << needle << "\" in:\n" << text;
}

TEST(Explain, PrintsThePlanWithoutRendering) {
  const auto r = run_vkvol({"render", wax_scene(), "--explain-only", "--size", "48x48", "--slices", "32", "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  expect_has(r.out, "plan: translucent, pruning on");
  expect_has(r.out, "passes per slice: 1 eye, 1 light");
  expect_has(r.out, "drawn after skipping");
  expect_has(r.out, "term indirect light: on (transport colours differ from 1 - alpha)");
  expect_has(r.out, "term surface shading: off (surface weight is 0");
  // The wax block's 96³ voxels would want a light texel each; the image's side doubled is the most.
  expect_has(r.out, "term light buffer size: on (96x96, twice the image's side, the most it is raised, towards the");
  expect_has(r.out, "buffer translucency light buffers: 2 x R32G32B32A32_SFLOAT 96x96, ");
  expect_has(r.out, "buffer eye buffer: R32G32B32A32_SFLOAT 48x48, 36.0 KiB (36864 B)");
  expect_has(r.out, "device memory: ");
  EXPECT_EQ(r.out.find("measured:"), std::string::npos) << r.out;
}

// --indirect physical: the term says why the light passes run, whatever the transport colours.
TEST(Explain, PhysicalIndirectLight) {
  const auto r = run_vkvol({"render", wax_scene(), "--explain-only", "--size", "48x48", "--slices", "32", "--quiet",
                            "--indirect", "physical"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  expect_has(r.out, "plan: translucent, pruning on");
  expect_has(r.out, "term indirect light: on (physical model: diffuse fluence from the albedo, sigma and g)");
}

TEST(Explain, TransportOneMinusAlphaRunsAsHalfAngle) {
  test::TempDir dir;
  const std::string tf = dir.file("tf.json");
  std::ofstream(tf) << R"({"reference_length": 0.05, "value_space": "normalized", "points": [
      {"value": 0.0, "color": [1, 1, 1], "alpha": 0.0}, {"value": 0.5, "color": [1, 1, 1], "alpha": 0.0},
      {"value": 0.6, "color": [1, 1, 1], "alpha": 0.5}, {"value": 1.0, "color": [1, 1, 1], "alpha": 0.5}]})";
  const auto pruned = run_vkvol({"render", wax_scene(), "--tf", tf, "--explain-only", "--size", "48x48", "--slices", "32"});
  EXPECT_EQ(pruned.exit_code, 0) << pruned.err;
  expect_has(pruned.out, "plan: translucent (runs as half-angle), pruning on");
  expect_has(pruned.out, "term indirect light: off (transport = 1 - alpha and no blur");
  expect_has(pruned.out, "buffer light buffer: R32_SFLOAT 96x96");
  EXPECT_EQ(pruned.out.find("translucency light buffers"), std::string::npos) << pruned.out;

  const auto full = run_vkvol({"render", wax_scene(), "--tf", tf, "--explain-only", "--no-prune", "--size", "48x48",
                           "--slices", "32"});
  EXPECT_EQ(full.exit_code, 0) << full.err;
  expect_has(full.out, "plan: translucent, pruning off");
  expect_has(full.out, "term indirect light: on (pruning off)");
}

// Supersampled, the light buffer is sized from the output (48²) and the plan says so; the eye
// buffer is the rendered size.
TEST(Explain, SupersampledLightBufferFollowsTheOutput) {
  const auto r = run_vkvol({"render", wax_scene(), "--explain-only", "--size", "48x48", "--supersample", "2",
                            "--slices", "32", "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  expect_has(r.out, "term light buffer size: on (96x96, twice the image's side, the most it is raised, towards the");
  expect_has(r.out, "(of the output, before supersampling)");
  expect_has(r.out, "buffer eye buffer: R32G32B32A32_SFLOAT 96x96, ");
}

TEST(Explain, DarkLightHasNoLightPasses) {
  const auto r = run_vkvol({"render", wax_scene(), "--light-intensity", "0", "--explain-only", "--size", "48x48",
                        "--slices", "32"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  expect_has(r.out, "passes per slice: 1 eye, 0 light");
  expect_has(r.out, "term light passes: off");
  expect_has(r.out, ", 0 light\n");
}

TEST(Explain, RendersAsUsualAndReportsWhatItMeasured) {
  test::TempDir dir;
  const std::string out = dir.file("wax.png");
  const auto r = run_vkvol({"render", wax_scene(), "--explain", "--size", "32x32", "--slices", "16", "-o", out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out));
  expect_has(r.out, "plan: translucent");
  expect_has(r.out, "measured: gpu ");
  expect_has(r.err, "vkvol: rendered 32x32");
}

TEST(Explain, NeedsTheGpuRenderer) {
  const auto r = run_vkvol({"render", wax_scene(), "--explain-only", "--reference"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_has(r.err, "--explain needs the GPU renderer");
}

}  // namespace
}  // namespace vkvol
