// `vkvol bench`, driven as a user would: outputs, their stable columns, the reference cache.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"

namespace vkvol {
namespace {

using test::run_vkvol;

TEST(Bench, SweepWritesCsvJsonTableAndPlotAndCachesTheReference) {
  test::TempDir dir;
  const std::string out = dir.file("bench"), cache = dir.file("cache");
  auto args = {std::string("bench"), std::string("--volume"), std::string("demo:cloud?n=24"), std::string("--size"),
               std::string("48x48"), std::string("--error-size"), std::string("24x24"), std::string("--sweep"),
               std::string("slices=8,24"), std::string("--sweep"), std::string("precision=16f"),
               std::string("--sweep"), std::string("light-buffer=1,0.5"), std::string("--frames"), std::string("1"),
               std::string("--reference-step"), std::string("0.05"), std::string("--out"), out,
               std::string("--cache"), cache};
  const auto r = run_vkvol(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("CPU reference"), std::string::npos) << r.err;

  const std::string csv = test::read_text(std::filesystem::path(out) / "bench.csv");
  // The documented, stable header (docs/PERFORMANCE.md).
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "scene,technique,width,height,slices,slices_drawn,precision,light_scale,light_width,light_height,"
            "tight_bounds,frames,gpu_ms_median,gpu_ms_min,gpu_ms_max,host_ms_median,host_ms_min,host_ms_max,eye_ms,"
            "light_ms,other_ms,fragments,fragments_per_s,ceiling_fraction,fetch_ceiling_fraction,drawn_box_fraction,"
            "rel_rmse,psnr_db,max_abs_r,max_abs_g,max_abs_b,max_abs_a,device_bytes,pareto,error_target,predicted_error,"
            "target_met,calibration_ms,variant,replayed,error_size,reference,reference_noise,reference_change");
  int rows = 0;
  for (char c : csv) rows += c == '\n';
  EXPECT_EQ(rows, 1 + 2 + 2 * 2) << "header, 2 view-aligned and 2×2 half-angle points\n" << csv;
  EXPECT_NE(csv.find("demo-cloud,half-angle,48,48,24,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",0.5,24,24,"), std::string::npos) << "half-size light buffer\n" << csv;

  const std::string json = test::read_text(std::filesystem::path(out) / "bench.json");
  EXPECT_NE(json.find("\"ceilings\""), std::string::npos);
  EXPECT_NE(json.find("\"rel_rmse\""), std::string::npos);
  const std::string md = test::read_text(std::filesystem::path(out) / "bench.md");
  EXPECT_NE(md.find("| half-angle | 24 | 16f |"), std::string::npos) << md;
  EXPECT_NE(md.find("Throughput ceiling"), std::string::npos) << md;
  // Each CPU reference was checked against its refinement, and the check says so.
  EXPECT_NE(md.find("Reference check — demo-cloud, single scattering at 24x24: refining the CPU reference (steps "
                    "halved, light rays doubled) changes it by "),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("Reference check — demo-cloud, emission-absorption at 24x24"), std::string::npos) << md;
  const std::string svg = test::read_text(std::filesystem::path(out) / "bench-demo-cloud.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("Pareto front"), std::string::npos);

  // Second run: both references come from the cache.
  const auto again = run_vkvol(args);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.err.find("CPU reference"), std::string::npos) << again.err;
}

// A reference as coarse as the errors it judges: bench says so in bench.md and on stderr, and the
// point carries what refining changed (nonzero); --no-reference-check skips the refinement.
TEST(Bench, ReferenceCheckWarnsWhenTheReferenceIsAsCoarseAsTheErrors) {
  test::TempDir dir;
  const std::string out = dir.file("bench"), cache = dir.file("cache");
  std::vector<std::string> args = {"bench", "--volume", "demo:cloud?n=24", "--size", "48x48", "--error-size", "24x24",
                                   "--sweep", "technique=view-aligned", "--sweep", "slices=256", "--sweep",
                                   "precision=32f", "--frames", "1", "--no-ceiling", "--reference-step", "0.1",
                                   "--out", out, "--cache", cache};
  const auto r = run_vkvol(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("vkvol bench: warning: demo-cloud, emission-absorption at 24x24"), std::string::npos) << r.err;
  const std::string md = test::read_text(std::filesystem::path(out) / "bench.md");
  EXPECT_NE(md.find("errors near it measure the reference, not the renderer"), std::string::npos) << md;
  const std::string csv = test::read_text(std::filesystem::path(out) / "bench.csv");
  const std::string row = csv.substr(csv.find('\n') + 1);
  const double change = std::stod(row.substr(row.rfind(',') + 1));
  EXPECT_GT(change, 0.0) << csv;

  args.push_back("--no-reference-check");
  const auto unchecked = run_vkvol(args);
  ASSERT_EQ(unchecked.exit_code, 0) << unchecked.err;
  EXPECT_EQ(unchecked.err.find("warning"), std::string::npos) << unchecked.err;
  EXPECT_EQ(test::read_text(std::filesystem::path(out) / "bench.md").find("Reference check"), std::string::npos);
}

// --reference ms: the lit techniques against the path tracer (cached, with its noise), the
// others against their own CPU reference.
TEST(Bench, MultipleScatteringReferenceForTheLitTechniques) {
  test::TempDir dir;
  auto args = {std::string("bench"), std::string("--volume"), std::string("demo:cloud?n=16"), std::string("--size"),
               std::string("16x16"), std::string("--error-size"), std::string("16x16"), std::string("--sweep"),
               std::string("technique=half-angle,view-aligned"), std::string("--sweep"), std::string("slices=16"),
               std::string("--sweep"), std::string("precision=32f"), std::string("--sweep"),
               std::string("light-buffer=1"), std::string("--frames"), std::string("1"), std::string("--no-ceiling"),
               std::string("--reference-step"), std::string("0.1"), std::string("--reference"), std::string("ms"),
               std::string("--ms-samples"), std::string("8"), std::string("--out"), dir.file("bench"),
               std::string("--cache"), dir.file("cache")};
  const auto r = run_vkvol(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("multiple scattering, 8 paths per pixel"), std::string::npos) << r.err;
  const std::string csv = test::read_text(std::filesystem::path(dir.file("bench")) / "bench.csv");
  const auto row = [&](const std::string& technique) {
    const std::size_t at = csv.find("demo-cloud," + technique + ",");
    return at == std::string::npos ? std::string() : csv.substr(at, csv.find('\n', at) - at);
  };
  const std::string lit = row("half-angle"), unlit = row("view-aligned");
  ASSERT_FALSE(lit.empty() || unlit.empty()) << csv;
  // The last three columns: reference, reference_noise, reference_change.
  const auto last = [](std::string line, int from_end) {
    for (int i = 0; i < from_end; ++i) line.erase(line.rfind(','));
    return std::stod(line.substr(line.rfind(',') + 1));
  };
  EXPECT_NE(lit.find(",ms,"), std::string::npos) << lit;
  EXPECT_GT(last(lit, 1), 0.0) << "a path-traced reference has noise: " << lit;
  EXPECT_EQ(last(lit, 0), 0.0) << "and is not refined: " << lit;
  EXPECT_NE(unlit.find(",cpu,"), std::string::npos) << unlit;
  EXPECT_EQ(last(unlit, 1), 0.0) << unlit;
  EXPECT_GT(last(unlit, 0), 0.0) << "the CPU reference is checked: " << unlit;
  const std::string md = test::read_text(std::filesystem::path(dir.file("bench")) / "bench.md");
  EXPECT_NE(md.find("against multiple scattering"), std::string::npos) << md;
  const auto again = run_vkvol(args);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.err.find("multiple scattering, 8 paths"), std::string::npos) << "cached: " << again.err;
}

// Each --ablate variant is a row of its own, timed interleaved; replaying variants time a frame
// that replayed, "no replay" one that recorded.
TEST(Bench, AblationsAddOneVariantEach) {
  test::TempDir dir;
  const auto r = run_vkvol({"bench", "--volume", "demo:cloud?n=24", "--size", "32x32", "--error-size", "16x16",
                            "--sweep", "technique=half-angle", "--sweep", "slices=16", "--sweep", "precision=16f",
                            "--sweep", "light-buffer=1", "--frames", "1", "--no-ceiling", "--reference-step", "0.1",
                            "--ablate", "replay,plan", "--ablate", "bricks", "--out", dir.file("bench"), "--cache",
                            dir.file("cache")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = test::read_text(std::filesystem::path(dir.file("bench")) / "bench.csv");
  int rows = 0;
  for (char c : csv) rows += c == '\n';
  EXPECT_EQ(rows, 1 + 4) << csv;
  EXPECT_NE(csv.find(",planned,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",no replay,0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",unplanned,0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",no bricks,1,"), std::string::npos) << csv;
  EXPECT_EQ(run_vkvol({"bench", "--ablate", "everything"}).exit_code, 2);
}

TEST(Bench, UsageErrorsExitTwo) {
  EXPECT_EQ(run_vkvol({"bench", "--sweep", "colour=1"}).exit_code, 2);
  EXPECT_EQ(run_vkvol({"bench", "--sweep", "slices=0"}).exit_code, 2);
  EXPECT_EQ(run_vkvol({"bench", "--frames"}).exit_code, 2);
  const auto help = run_vkvol({"bench", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--sweep AXIS=LIST"), std::string::npos);
}

TEST(Bench, MissingReferenceImageIsARuntimeFailure) {
  test::TempDir dir;
  const auto r = run_vkvol({"bench", "--reference", dir.file("none.exr"), "--out", dir.file("o")});
  EXPECT_EQ(r.exit_code, 1) << r.err;
}

}  // namespace
}  // namespace vkvol
