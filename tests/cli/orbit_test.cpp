// `vkvol render --orbit N`: a turntable in one process, frames from a pattern, all or nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_support.h"
#include "vkvol/image.h"

namespace vkvol {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kScene = {"render", "--quiet", "--volume", "demo:cloud?n=32", "--size", "48x48",
                                         "--slices", "48"};

test::CommandResult vkvol_with(std::vector<std::string> extra) {
  std::vector<std::string> args = kScene;
  args.insert(args.end(), extra.begin(), extra.end());
  return test::run_vkvol(args);
}

// Consecutive frames (the last back to the first) differ by about the same amount: no frame is
// out of place, none repeats. Frame 0 is the single render's image.
TEST(Orbit, FramesTurnSmoothlyAndStartAtTheSingleView) {
  test::TempDir dir;
  const auto r = vkvol_with({"--orbit", "12", "-o", dir.file("f_%02d.exr")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<Image> frames;
  for (int k = 0; k < 12; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "f_%02d.exr", k);
    auto image = read_exr(dir.file(name));
    ASSERT_TRUE(image.ok()) << name << ": " << image.error().message;
    frames.push_back(std::move(image).value());
  }
  EXPECT_FALSE(fs::exists(dir.file("f_12.exr")));
  std::vector<double> steps;
  for (int k = 0; k < 12; ++k) steps.push_back(compare_images(frames[std::size_t((k + 1) % 12)], frames[std::size_t(k)]).relative_rmse);
  std::vector<double> sorted = steps;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[6], largest = sorted.back();
  std::printf("[measured] frame-to-frame relative RMSE: median %.3f, min %.3f, max %.3f\n", median, sorted.front(), largest);
  EXPECT_GT(sorted.front(), 0.01) << "every frame shows a new view";
  EXPECT_LT(largest, 2.0 * median) << "no frame out of place";

  ASSERT_EQ(vkvol_with({"-o", dir.file("single.exr")}).exit_code, 0);
  EXPECT_EQ(compare_images(*read_exr(dir.file("single.exr")), frames[0]).rmse, 0.0);
}

// A frame that cannot be written leaves no frame behind, and a file that was at a frame's path
// keeps its content.
TEST(Orbit, AllOrNothing) {
  test::TempDir dir;
  std::ofstream(dir.file("f_0.png")) << "keep me";
  fs::create_directory(dir.file("f_3.png"));  // frame 3's path is a directory
  const auto r = vkvol_with({"--orbit", "5", "-o", dir.file("f_%d.png")});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(test::read_text(dir.file("f_0.png")), "keep me");
  for (const char* name : {"f_1.png", "f_2.png", "f_4.png"}) EXPECT_FALSE(fs::exists(dir.file(name))) << name;
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) entries += e.path().filename().string().rfind("f_", 0) == 0;
  EXPECT_EQ(entries, 2u) << "no temporaries left";
}

TEST(Orbit, PatternsAndFlagsAreChecked) {
  test::TempDir dir;
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--orbit", "4", "-o", dir.file("f.png")},
        std::vector<std::string>{"--orbit", "4", "-o", dir.file("f_%s.png")},
        std::vector<std::string>{"--orbit", "4", "-o", dir.file("f_%d_%d.png")},
        std::vector<std::string>{"--orbit", "0", "-o", dir.file("f_%d.png")},
        std::vector<std::string>{"--orbit", "4", "--orbit-axis", "w", "-o", dir.file("f_%d.png")},
        std::vector<std::string>{"--orbit", "4", "--orbit-degrees", "0", "-o", dir.file("f_%d.png")}}) {
    const auto r = vkvol_with(bad);
    EXPECT_EQ(r.exit_code, 2) << bad[bad.size() - 1] << ": " << r.err;
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
  // "%%" is a percent sign; a world axis and a part turn work.
  const auto ok = vkvol_with({"--orbit", "2", "--orbit-axis", "z", "--orbit-degrees", "90", "-o", dir.file("a%%_%d.png")});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(dir.file("a%_0.png")));
  EXPECT_TRUE(fs::exists(dir.file("a%_1.png")));
}

}  // namespace
}  // namespace vkvol
