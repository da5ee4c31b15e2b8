// `vkvol render --error` and `vkvol bench --error-targets`, driven as a user would: the choice
// line, --quiet and --explain, and the bench's error-target columns.
#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace vkvol {
namespace {

using test::run_vkvol;

TEST(ErrorTargetCli, RenderPrintsTheChoiceAndWritesTheImage) {
  test::TempDir dir;
  const std::vector<std::string> args = {"render", "--volume", "demo:cloud?n=24", "--size", "48x48", "--technique",
                                         "half-angle", "--error", "0.05", "-o", dir.file("a.png")};
  const auto r = run_vkvol(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("vkvol: --error 0.05: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("predicted error"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("a.png")));

  std::vector<std::string> quiet = args;
  quiet.insert(quiet.begin() + 1, "--quiet");
  const auto q = run_vkvol(quiet);
  ASSERT_EQ(q.exit_code, 0) << q.err;
  EXPECT_EQ(q.err, "");

  const auto e = run_vkvol({"render", "--volume", "demo:cloud?n=24", "--size", "48x48", "--error", "0.05",
                            "--explain-only", "--quiet"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_EQ(e.out.rfind("error target: ", 0), 0u) << e.out;
  EXPECT_NE(e.out.find("plan: half-angle"), std::string::npos) << e.out << "(the scene default: lit)";
}

TEST(ErrorTargetCli, BenchReportsEachTargetAndWhetherItWasMet) {
  test::TempDir dir;
  const std::string out = dir.file("bench");
  // The sweep's error size is smaller; error targets are measured at the timed size regardless.
  const auto r = run_vkvol({"bench", "--volume", "demo:cloud?n=24", "--size", "48x48", "--error-size", "24x24",
                            "--sweep", "technique=view-aligned", "--error-targets", "0.05,0.02", "--frames", "1",
                            "--no-ceiling", "--out", out, "--cache", dir.file("cache")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = test::read_text(std::filesystem::path(out) / "bench.csv");
  std::vector<std::string> lines;
  std::istringstream ss(csv);
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 3u) << csv;
  // Columns by name: later columns may be appended.
  auto cells_of = [](const std::string& row) {
    std::vector<std::string> cells;
    std::istringstream cs(row);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    return cells;
  };
  const std::vector<std::string> header = cells_of(lines[0]);
  auto cell = [&](int line, const std::string& column) {
    const auto at = std::find(header.begin(), header.end(), column);
    EXPECT_NE(at, header.end()) << column;
    const std::vector<std::string> cells = cells_of(lines[line]);
    const auto i = std::size_t(at - header.begin());
    return i < cells.size() ? cells[i] : std::string();
  };
  EXPECT_EQ(cell(1, "error_target"), "0.05") << lines[1];
  EXPECT_EQ(cell(2, "error_target"), "0.02") << lines[2];
  for (int i : {1, 2}) {
    EXPECT_GT(std::stod(cell(i, "predicted_error")), 0.0) << lines[i];
    EXPECT_EQ(cell(i, "target_met"), "1") << "target not met: " << lines[i];
    EXPECT_EQ(cell(i, "error_size"), "48x48") << lines[i];
    EXPECT_GT(std::stod(cell(i, "reference_change")), 0.0) << "the timed-size reference is checked: " << lines[i];
  }
  const std::string md = test::read_text(std::filesystem::path(out) / "bench.md");
  // Only the reference at the timed size is rendered and checked: no point is judged at 24x24.
  EXPECT_NE(md.find("Reference check — demo-cloud, emission-absorption at 48x48"), std::string::npos) << md;
  EXPECT_EQ(md.find("at 24x24"), std::string::npos) << md;
  // The error-target table: one view-aligned row per target, the target in its own cell.
  int rows_with_target[2] = {0, 0};
  std::istringstream md_lines(md);
  for (std::string l; std::getline(md_lines, l);) {
    if (l.rfind("| view-aligned |", 0) != 0) continue;
    rows_with_target[0] += l.find("| 5% |") != std::string::npos;
    rows_with_target[1] += l.find("| 2% |") != std::string::npos;
  }
  EXPECT_EQ(rows_with_target[0], 1) << md;
  EXPECT_EQ(rows_with_target[1], 1) << md;
}

}  // namespace
}  // namespace vkvol
