// Early ray termination from the command line: --termination-opacity and the scene's
// "termination_opacity" reach the render and the plan's "early termination" term (the error rows
// are in cli_errors_test.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace vkvol {
namespace {

using test::run_vkvol;

TEST(TerminationCli, FlagRendersAndReachesThePlan) {
  test::TempDir dir;
  const std::string out = dir.file("a.png");
  const auto r = run_vkvol({"render", "--volume", "demo:cloud?n=24", "--size", "48x48", "--slices", "32",
                            "--termination-opacity", "0.999", "--explain", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out));
  EXPECT_NE(r.out.find("early termination"), std::string::npos) << r.out;

  const auto one = run_vkvol({"render", "--volume", "demo:cloud?n=24", "--size", "48x48", "--slices", "32",
                              "--termination-opacity", "1", "--explain-only"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.out.find("termination opacity 1"), std::string::npos) << one.out;
}

TEST(TerminationCli, SceneKeyReachesThePlan) {
  test::TempDir dir;
  const std::string scene = dir.file("scene.json");
  std::ofstream(scene) << R"({"volume": "demo:cloud?n=24", "image": {"width": 48, "height": 48},
                              "slices": 32, "termination_opacity": 1})";
  const auto r = run_vkvol({"render", scene, "--explain-only"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("termination opacity 1"), std::string::npos) << r.out;
  // The flag overrides the scene.
  const auto flag = run_vkvol({"render", scene, "--termination-opacity", "0.999", "--explain-only"});
  ASSERT_EQ(flag.exit_code, 0) << flag.err;
  EXPECT_EQ(flag.out.find("termination opacity 1"), std::string::npos) << flag.out;
}

}  // namespace
}  // namespace vkvol
