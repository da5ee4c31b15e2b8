// `vkvol switching-report` and `--technique axis-aligned`, driven as a user would.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.h"

namespace vkvol {
namespace {

using test::run_vkvol;

TEST(SwitchingReport, SweepWritesTableCsvAndStrip) {
  test::TempDir dir;
  const std::string csv = dir.file("sweep.csv"), strip = dir.file("strip.png");
  const auto r = run_vkvol({"switching-report", "--volume", "demo:cloud?n=16", "--size", "16x16", "--from", "43",
                            "--to", "47", "--step", "1", "--timing-size", "32x32", "--timing-repeats", "1", "--csv",
                            csv, "--strip", strip});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("axis-aligned stacks: 49152 bytes"), std::string::npos) << r.out;  // 3 × 16³ × 4
  EXPECT_NE(r.out.find("<- stack switch"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("switch z->x between 44.00° and 45.00°"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("render time at 32x32"), std::string::npos) << r.out;
  std::ifstream in(csv);
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 1 + 5) << "header and one row per frame";
  EXPECT_TRUE(std::filesystem::exists(strip));
}

TEST(SwitchingReport, BadFlagsAreUsageErrors) {
  EXPECT_EQ(run_vkvol({"switching-report", "--axis", "w"}).exit_code, 2);
  EXPECT_EQ(run_vkvol({"switching-report", "--from", "50", "--to", "40"}).exit_code, 2);
  EXPECT_EQ(run_vkvol({"switching-report", "--strip", "out.exr"}).exit_code, 2);
  const auto help = run_vkvol({"switching-report", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--timing-size"), std::string::npos);
}

TEST(SwitchingReport, AxisAlignedRendersFromTheCliWithValidation) {
  test::TempDir dir;
  const std::string out = dir.file("axis.png");
  const auto r = run_vkvol({"render", "--volume", "demo:shell?n=16", "--technique", "axis-aligned", "--size", "24x24",
                            "--validate", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("axis-aligned"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace vkvol
