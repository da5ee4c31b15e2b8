// vkvol render --bricks (one process, bricks in turn) and --distributed (one brick per MPI rank,
// mpirun): equal to the single-process render, failures ending the job with one line from rank 0
// and no output.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"
#include "volume_files.h"
#include "vkvol/image.h"
#include "vkvol/math.h"

namespace vkvol {
namespace {

namespace fs = std::filesystem;
using Args = std::vector<std::string>;

// A lit cloud, small enough for eight ranks on two cores; 32f buffers, no early termination (a
// brick renders without it, so the single-process image must too) and float EXR output.
Args scene(const std::string& technique) {
  return {"render", "--volume", "demo:cloud?n=40", "--size", "72x64", "--slices", "96", "--technique", technique,
          "--precision", "32f", "--termination-opacity", "1", "--exr-float", "--quiet"};
}

Args with(Args a, const Args& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

double relative_rmse(const std::string& test, const std::string& reference) {
  auto a = read_exr(test), b = read_exr(reference);
  EXPECT_TRUE(a.ok() && b.ok()) << test << " / " << reference;
  if (!a.ok() || !b.ok()) return INFINITY;
  EXPECT_TRUE(a->all_finite());
  return compare_images(*a, *b).relative_rmse;
}

TEST(Bricks, OneProcessViewAlignedEqualsTheWholeRender) {
  test::TempDir dir;
  ASSERT_EQ(test::run_vkvol(with(scene("view-aligned"), {"-o", dir.file("whole.exr")})).exit_code, 0);
  for (const std::string bricks : {"2,1,1", "1,2,2", "2,2,2"}) {
    const auto r = test::run_vkvol(with(scene("view-aligned"), {"--bricks", bricks, "-o", dir.file("b.exr")}));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_LT(relative_rmse(dir.file("b.exr"), dir.file("whole.exr")), 1e-5) << bricks;
  }
}

// A volume over the texture limit (forced low here) is split into bricks, not refused.
TEST(Bricks, VolumeOverTheTextureLimitIsBricked) {
  test::TempDir dir;
  ASSERT_EQ(test::run_vkvol(with(scene("view-aligned"), {"-o", dir.file("whole.exr")})).exit_code, 0);
  Args over = with(scene("view-aligned"), {"--texture-limit", "16", "-o", dir.file("limited.exr")});
  over.erase(std::find(over.begin(), over.end(), "--quiet"));
  const auto r = test::run_vkvol(over);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("bricks of at most 16 voxels a side, rendered in turn"), std::string::npos) << r.err;
  EXPECT_LT(relative_rmse(dir.file("limited.exr"), dir.file("whole.exr")), 1e-5);
}

// Translucency's two indirect models: the wax block's hand-set transport colours and blur
// (Kniss), and the demo cloud with the physical model; the light across and along brick faces.
std::vector<Args> translucent_scenes() {
  const Args common = {"--size", "64x56", "--slices", "80", "--precision", "32f", "--termination-opacity", "1",
                       "--exr-float", "--quiet"};
  return {with({"render", std::string(VKVOL_SOURCE_DIR) + "/scenes/wax.json", "--volume", "demo:wax?n=40"}, common),
          with({"render", "--volume", "demo:cloud?n=40", "--technique", "translucent", "--indirect", "physical"},
               common)};
}

// Translucency in bricks: the light passes of every brick run from all bricks' light samples.
TEST(Bricks, OneProcessTranslucentEqualsTheWholeRender) {
  test::TempDir dir;
  for (const Args& scene : translucent_scenes())
    for (const std::string light : {"0.3,-1,0.2", "1,0,0"}) {
      const Args lit = with(scene, {"--light-dir", light});
      ASSERT_EQ(test::run_vkvol(with(lit, {"-o", dir.file("whole.exr")})).exit_code, 0);
      for (const std::string bricks : {"2,1,1", "2,2,2"}) {
        const auto r = test::run_vkvol(with(lit, {"--bricks", bricks, "-o", dir.file("b.exr")}));
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_LT(relative_rmse(dir.file("b.exr"), dir.file("whole.exr")), 1e-5) << scene[1] << " " << light << " " << bricks;
      }
    }
}

// Axis-aligned slicing is not drawn in bricks: asked for, or forced by the texture limit, it is
// one line, before anything renders, and no file.
TEST(Bricks, AxisAlignedIsRefusedInOneLine) {
  test::TempDir dir;
  const Args axis = with(scene("axis-aligned"), {"-o", dir.file("t.exr")});
  const auto asked = test::run_vkvol(with(axis, {"--bricks", "2,1,1"}));
  EXPECT_EQ(asked.exit_code, 2);
  EXPECT_NE(asked.err.find("bricks render view-aligned, half-angle or translucent slicing, not axis-aligned"),
            std::string::npos)
      << asked.err;
  const auto forced = test::run_vkvol(with(axis, {"--texture-limit", "16"}));
  EXPECT_EQ(forced.exit_code, 1);
  EXPECT_NE(forced.err.find("the volume exceeds --texture-limit 16 and is split into bricks"), std::string::npos)
      << forced.err;
  EXPECT_FALSE(fs::exists(dir.file("t.exr")));
}

// Half-angle across bricks, lights along the faces and past the 90° flip included.
TEST(Bricks, OneProcessHalfAngleEqualsTheWholeRender) {
  test::TempDir dir;
  for (const std::string light : {"0.3,-1,0.2", "1,0,0", "-0.2,0.4,1"}) {
    const Args lit = with(scene("half-angle"), {"--light-dir", light});
    ASSERT_EQ(test::run_vkvol(with(lit, {"-o", dir.file("whole.exr")})).exit_code, 0);
    for (const std::string bricks : {"2,1,1", "2,2,2"}) {
      const auto r = test::run_vkvol(with(lit, {"--bricks", bricks, "-o", dir.file("b.exr")}));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      EXPECT_LT(relative_rmse(dir.file("b.exr"), dir.file("whole.exr")), 1e-5) << light << " " << bricks;
    }
  }
}

#ifdef VKVOL_HAVE_MPI

// mpirun, allowed to run as root (CI containers) and to put more ranks than cores on a machine.
std::string mpirun(int ranks) {
  std::string cmd = "mpirun --oversubscribe -np " + std::to_string(ranks);
  if (geteuid() == 0) cmd += " --allow-run-as-root";
  return cmd;
}
std::string command_line(const Args& args) {
  std::string cmd = test::shell_quote(test::cli_path());
  for (const std::string& a : args) cmd += " " + test::shell_quote(a);
  return cmd;
}

TEST(Distributed, RanksEqualTheSingleProcessRender) {
  test::TempDir dir;
  for (const std::string technique : {"view-aligned", "half-angle"})
    // The second light runs along two brick faces and towards the eye (past the 90° flip).
    for (const std::string light : {"0.3,-1,0.2", "0,0,1"}) {
      const Args base = with(scene(technique), {"--light-dir", light});
      ASSERT_EQ(test::run_vkvol(with(base, {"-o", dir.file("single.exr")})).exit_code, 0);
      for (const auto& [ranks, bricks] :
           std::vector<std::pair<int, std::string>>{{2, "2,1,1"}, {4, "1,2,2"}, {8, "2,2,2"}}) {
        const auto r = test::run_command(
            mpirun(ranks) + " " + command_line(with(base, {"--distributed", "--bricks", bricks, "-o", dir.file("d.exr")})));
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_LT(relative_rmse(dir.file("d.exr"), dir.file("single.exr")), 1e-5) << technique << " " << light << " " << bricks;
      }
      if (technique == "view-aligned") break;  // no light
    }
}

TEST(Distributed, TranslucentRanksEqualTheSingleProcessRender) {
  test::TempDir dir;
  for (const Args& scene : translucent_scenes()) {
    const Args base = with(scene, {"--light-dir", "0.3,-1,0.2"});
    ASSERT_EQ(test::run_vkvol(with(base, {"-o", dir.file("single.exr")})).exit_code, 0);
    for (const auto& [ranks, bricks] : std::vector<std::pair<int, std::string>>{{2, "2,1,1"}, {4, "1,2,2"}, {8, "2,2,2"}}) {
      const auto r = test::run_command(
          mpirun(ranks) + " " + command_line(with(base, {"--distributed", "--bricks", bricks, "-o", dir.file("d.exr")})));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      EXPECT_LT(relative_rmse(dir.file("d.exr"), dir.file("single.exr")), 1e-5) << scene[1] << " " << bricks;
    }
  }
}

// With the transfer function given, each rank reads only its brick's voxels from the file (a raw
// volume here), and the value range and visible box are reduced over the ranks.
TEST(Distributed, RanksReadOnlyTheirBricks) {
  test::TempDir dir;
  std::string raw;
  const int n = 30;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 p = glm::dvec3(i, j, k) / double(n - 1) * 2.0 - 1.0;
        const float v = float(std::max(0.0, 0.9 - glm::length(p)) * (1.5 + std::sin(5.0 * p.x)));
        raw.append(reinterpret_cast<const char*>(&v), sizeof v);
      }
  test::write_bytes(dir.file("v.raw"), raw);
  test::write_bytes(dir.file("tf.json"),
                   R"({"points": [{"value": 0.0, "color": [1, 0.8, 0.6], "alpha": 0.0},)"
                   R"( {"value": 0.4, "color": [1, 0.7, 0.5], "alpha": 0.7}, {"value": 2.0, "color": [0.9, 0.9, 1], "alpha": 1}]})");
  // With the transfer function given, and with the default one from the histogram (combined
  // over the ranks pass by pass: the same transfer function as one process finds).
  for (const bool given : {true, false})
    for (const std::string technique : {"view-aligned", "half-angle"}) {
      Args base = {"render", "--volume", dir.file("v.raw"), "--raw-dims", "30,30,30", "--raw-type", "float32",
                   "--technique", technique, "--size", "64x64", "--slices", "64", "--precision", "32f",
                   "--termination-opacity", "1", "--exr-float", "--light-dir", "0.2,-1,0.3"};
      if (given) base = with(base, {"--tf", dir.file("tf.json")});
      const auto single = test::run_vkvol(with(base, {"-o", dir.file("single.exr")}));
      ASSERT_EQ(single.exit_code, 0) << single.err;
      const auto r =
          test::run_command(mpirun(4) + " " + command_line(with(base, {"--distributed", "-o", dir.file("d.exr")})));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      // Rank 0 holds its brick, not the volume: 15 voxels across, a ghost voxel for trilinear
      // samples, one for a slab's reach, and one more where the transfer function (not known
      // before the histogram) might shade surfaces.
      const bool surfaces_possible = !given && technique == "half-angle";
      EXPECT_NE(r.err.find(std::string("as 2x2x1 bricks of 30x30x30, rank 0's ") +
                           (surfaces_possible ? "18x18x30" : "17x17x30")),
                std::string::npos)
          << r.err;
      const auto tf_line = [](const std::string& err) { return err.substr(err.find("transfer function:")); };
      if (!given) {
        EXPECT_EQ(tf_line(r.err).substr(0, 120), tf_line(single.err).substr(0, 120));
      }
      EXPECT_LT(relative_rmse(dir.file("d.exr"), dir.file("single.exr")), 1e-5) << technique << " " << given;
    }
}

TEST(Distributed, FailingRankEndsTheJobWithOneLineAndNoOutput) {
  test::TempDir dir;
  const std::string out = dir.file("d.exr");
  // Rank 1 asks for a device that does not exist; rank 0 is fine and must not write.
  const Args ok = with(scene("view-aligned"), {"--distributed", "-o", out});
  const auto r = test::run_command(mpirun(1) + " " + command_line(ok) + " : -np 1 " +
                                   command_line(with(ok, {"--device", "no-such-device"})));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(r.err.find("vkvol: error: rank 1: "), std::string::npos) << r.err;
  std::size_t lines = 0;
  for (std::size_t at = r.err.find("vkvol:"); at != std::string::npos; at = r.err.find("vkvol:", at + 1)) ++lines;
  EXPECT_EQ(lines, 1u) << r.err;
}

// Rank 0 cannot write: every rank learns it and the job ends (under a minute, not a hang).
TEST(Distributed, FailedWriteEndsEveryRank) {
  const auto r = test::run_command("timeout 60 " + mpirun(2) + " " +
                                   command_line(with(scene("view-aligned"), {"--distributed", "-o", "/proc/no.exr"})));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.exit_code, 124) << "the job hung";
  EXPECT_NE(r.err.find("vkvol: error: cannot write /proc/no.exr"), std::string::npos) << r.err;
}

TEST(Distributed, KilledRankEndsTheJobWithNoOutput) {
  test::TempDir dir;
  const std::string out = dir.file("d.exr");
  // A render long enough to be killed in (about ten seconds on two cores); the newest rank is
  // killed three seconds in.
  const Args slow = {"render", "--volume", "demo:cloud?n=96", "--size", "1024x1024", "--slices", "4096",
                     "--technique", "view-aligned", "--distributed", "--quiet", "-o", out};
  const std::string script = "{ (" + mpirun(2) + " " + command_line(slow) + "; echo \"rc=$?\") & sleep 3; " +
                             "pkill -9 -n -f -- '--distributed --quiet -o " + out + "'; wait; }";
  const auto r = test::run_command(script);
  const std::string said = r.out + r.err;
  EXPECT_EQ(said.find("rc=0"), std::string::npos) << said;
  EXPECT_NE(said.find("rc="), std::string::npos) << said;
  EXPECT_FALSE(fs::exists(out));
}

#else

TEST(Distributed, RefusedWithoutMpi) {
  test::TempDir dir;
  const auto r = test::run_vkvol(with(scene("view-aligned"), {"--distributed", "-o", dir.file("d.exr")}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("built without MPI"), std::string::npos) << r.err;
}

#endif

}  // namespace
}  // namespace vkvol
