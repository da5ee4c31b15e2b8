// The hostile-input probe's reproductions that are not a single failing command: files the user
// already had, signals during a write, permissions, warnings for flags a technique ignores, a
// volume as the argument, help generated from the flag tables, and bench.json as JSON. (The single
// failing commands are rows of cli_errors_test.cpp.)
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_command.h"
#include "info_command.h"
#include "render_command.h"
#include "switching_report.h"
#include "test_support.h"
#include "vkvol/render_settings.h"
#include "vkvol/volume_io.h"

extern char** environ;

namespace vkvol {
namespace {

namespace fs = std::filesystem;
using cli::BenchOptions;
using cli::InfoOptions;
using cli::RenderOptions;
using cli::SwitchingReportOptions;
using test::run_vkvol;

const std::string kDemo = "demo:shell?n=16";

void write_file(const fs::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

std::vector<fs::path> entries(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename());
  std::sort(out.begin(), out.end());
  return out;
}

// With -o keep.png -o new.exr and the second write failing (a file-size limit the PNG fits under
// and the float EXR does not), keep.png is what it was: the rollback removed it before.
TEST(HostileInput, FailedMultiOutputKeepsTheUsersExistingFile) {
  test::TempDir dir;
  write_file(dir.path() / "keep.png", "the user's own file");
  const std::string line = "ulimit -f 64; " + test::shell_quote(test::cli_path()) +
                           " render --quiet --volume '" + kDemo + "' --size 256x256 --slices 8 --exr-float -o " +
                           test::shell_quote(dir.file("keep.png")) + " -o " + test::shell_quote(dir.file("new.exr"));
  const test::CommandResult r = test::run_command(line);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("new.exr"), std::string::npos) << r.err;
  EXPECT_EQ(test::read_text(dir.path() / "keep.png"), "the user's own file");
  EXPECT_EQ(entries(dir.path()), std::vector<fs::path>{"keep.png"}) << "nothing but the user's file remains";
}

// A failing render leaves a file already at -o as it was.
TEST(HostileInput, FailedRenderLeavesAnExistingOutputUntouched) {
  test::TempDir dir;
  write_file(dir.path() / "out.png", "before");
  const auto r = run_vkvol({"render", "--volume", dir.file("missing.nrrd"), "-o", dir.file("out.png")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(test::read_text(dir.path() / "out.png"), "before");
}

// SIGINT or SIGTERM while the image is written: the process ends by the signal, and neither the
// output nor a temporary (".out.exr.tmp-...") remains.
void interrupt_during_write(int signal, const std::string& output_name) {
  test::TempDir dir;
  const std::string cli = test::cli_path(), out = dir.file(output_name);
  std::vector<std::string> args = {cli, "render", "--volume", kDemo, "--size", "4096x4096", "--slices", "2",
                                   "--exr-float", "-o", out};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], 2);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, cli.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  // The "rendered" line comes just before the write starts, which takes seconds at this size.
  std::string err;
  char buf[512];
  while (err.find("vkvol: rendered") == std::string::npos) {
    const ssize_t n = ::read(pipe_fds[0], buf, sizeof buf);
    if (n <= 0) break;
    err.append(buf, std::size_t(n));
  }
  ASSERT_NE(err.find("vkvol: rendered"), std::string::npos) << err;
  // Signal once the write has started: when its temporary file exists.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (entries(dir.path()).empty() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_FALSE(entries(dir.path()).empty()) << "no temporary appeared";
  ASSERT_EQ(::kill(pid, signal), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ::close(pipe_fds[0]);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the write finished before the signal; status " << status;
  EXPECT_EQ(WTERMSIG(status), signal);
  EXPECT_TRUE(entries(dir.path()).empty()) << "left behind: " << entries(dir.path()).front();
}

TEST(HostileInput, SigintDuringTheWriteLeavesNothing) { interrupt_during_write(SIGINT, "out.exr"); }
TEST(HostileInput, SigtermDuringTheWriteLeavesNothing) { interrupt_during_write(SIGTERM, "out.png"); }

mode_t mode_of(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0);
  return st.st_mode & 07777;
}

// Overwriting keeps a 0600 file 0600 (it became 0644); a new file follows the umask as cp would.
TEST(HostileInput, OverwriteKeepsTheModeAndNewFilesFollowTheUmask) {
  test::TempDir dir;
  const fs::path secret = dir.path() / "secret.png";
  write_file(secret, "old");
  ASSERT_EQ(::chmod(secret.c_str(), 0600), 0);
  auto r = run_vkvol({"render", "--quiet", "--volume", kDemo, "--size", "32x32", "--slices", "8", "-o", secret.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(test::read_text(secret), "old");
  EXPECT_EQ(mode_of(secret), mode_t(0600));

  const fs::path fresh = dir.path() / "fresh.exr";
  const auto r2 = test::run_command("umask 027; " + test::shell_quote(test::cli_path()) + " render --quiet --volume '" +
                                    kDemo + "' --size 32x32 --slices 8 -o " + test::shell_quote(fresh.string()));
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(mode_of(fresh), mode_t(0640));
}

// A flag the technique does not read is said once, and the render still succeeds.
TEST(HostileInput, IgnoredLightFlagsWarnOnce) {
  test::TempDir dir;
  const auto r = run_vkvol({"render", "--quiet", "--volume", kDemo, "--size", "32x32", "--slices", "8", "--technique",
                            "view-aligned", "--light-dir", "0,-1,0", "--phase-g", "0.3", "-o", dir.file("v.png")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto err = lines_of(r.err);
  ASSERT_EQ(err.size(), 1u) << r.err;
  EXPECT_EQ(err[0].rfind("vkvol: warning: view-aligned", 0), 0u) << err[0];
  EXPECT_NE(err[0].find("--light-dir, --phase-g"), std::string::npos) << err[0];

  // A transfer function without indirect or surface terms gives translucency nothing to add.
  write_file(dir.path() / "plain.json", R"({"value_space": "normalized", "indirect": {"blur_angle_deg": 0},
    "points": [{"value": 0, "alpha": 0}, {"value": 1, "alpha": 0.5}]})");
  const auto t = run_vkvol({"render", "--quiet", "--volume", kDemo, "--size", "32x32", "--slices", "8", "--technique",
                            "translucent", "--tf", dir.file("plain.json"), "-o", dir.file("t.png")});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto terr = lines_of(t.err);
  ASSERT_EQ(terr.size(), 1u) << t.err;
  EXPECT_NE(terr[0].find("warning: translucent"), std::string::npos) << terr[0];

  // Lit and used: no warning.
  const auto h = run_vkvol({"render", "--quiet", "--volume", kDemo, "--size", "32x32", "--slices", "8", "--technique",
                            "half-angle", "--light-dir", "0,-1,0", "-o", dir.file("h.png")});
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_TRUE(h.err.empty()) << h.err;
}

// `vkvol render FILE.nrrd -o x.png`, as `paraview FILE` takes a file (it failed as "invalid JSON").
TEST(HostileInput, AVolumeAsTheArgumentIsRendered) {
  test::TempDir dir;
  std::string nrrd = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8 8\nencoding: raw\n\n";
  for (int i = 0; i < 512; ++i) nrrd += char(i % 200);
  write_file(dir.path() / "v.nrrd", nrrd);
  const auto r = run_vkvol({"render", "--quiet", dir.file("v.nrrd"), "--size", "32x32", "-o", dir.file("v.png")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "v.png"));
  const auto demo = run_vkvol({"render", "--quiet", kDemo, "--size", "32x32", "-o", dir.file("d.png")});
  ASSERT_EQ(demo.exit_code, 0) << demo.err;
  const auto twice = run_vkvol({"render", dir.file("v.nrrd"), "--volume", kDemo, "-o", dir.file("x.png")});
  EXPECT_EQ(twice.exit_code, 2) << twice.err;
}

// Help comes from the flag tables: every flag of every command is in its --help (and render's and
// info's in the overview), and every technique and demo volume is named in the help, in
// docs/FORMATS.md and in the error for an unknown name.
TEST(HostileInput, HelpNamesEveryFlagTechniqueAndDemoVolume) {
  RenderOptions render;
  InfoOptions info;
  SwitchingReportOptions report;
  BenchOptions bench;
  const std::string overview = run_vkvol({"--help"}).out;
  for (const cli::Command& c : {cli::render_command(render), cli::info_command(info),
                                cli::switching_report_command(report), cli::bench_command(bench)}) {
    const auto help = run_vkvol({c.name, "--help"});
    ASSERT_EQ(help.exit_code, 0) << c.name;
    for (const cli::FlagGroup& g : c.groups)
      for (const cli::Flag& f : g.flags) {
        EXPECT_NE(help.out.find("  " + f.name + " "), std::string::npos) << c.name << " --help lacks " << f.name;
        if (c.name == "render" || c.name == "info") {
          EXPECT_NE(overview.find("  " + f.name + " "), std::string::npos) << "vkvol --help lacks " << f.name;
        }
      }
  }
  const std::string render_help = run_vkvol({"render", "--help"}).out;
  const std::string formats = test::read_text(fs::path(VKVOL_SOURCE_DIR) / "docs" / "FORMATS.md");
  const auto unknown_technique = run_vkvol({"render", "--technique", "splatting", "-o", "x.png"});
  for (Technique t : all_techniques()) {
    EXPECT_NE(render_help.find(to_string(t)), std::string::npos) << to_string(t);
    EXPECT_NE(formats.find(std::string("`") + to_string(t) + "`"), std::string::npos) << "FORMATS.md lacks " << to_string(t);
    EXPECT_NE(unknown_technique.err.find(to_string(t)), std::string::npos) << unknown_technique.err;
  }
  const auto unknown_demo = run_vkvol({"info", "demo:teapot"});
  for (std::string_view d : demo_volume_names()) {
    const std::string name = "demo:" + std::string(d);
    EXPECT_NE(render_help.find(name), std::string::npos) << name;
    EXPECT_NE(overview.find(name), std::string::npos) << name;
    EXPECT_NE(formats.find(name), std::string::npos) << "FORMATS.md lacks " << name;
    EXPECT_NE(unknown_demo.err.find(std::string(d)), std::string::npos) << unknown_demo.err;
  }
}

// bench.json is JSON (the variant column was written unquoted), with the CSV's rows and columns.
TEST(HostileInput, BenchJsonParses) {
  test::TempDir dir;
  const auto r = run_vkvol({"bench", "--volume", "demo:cloud?n=16", "--size", "24x24", "--error-size", "16x16",
                            "--sweep", "technique=half-angle", "--sweep", "slices=8", "--sweep", "precision=16f",
                            "--sweep", "light-buffer=1", "--frames", "1", "--warmup", "0", "--no-ceiling",
                            "--reference-step", "0.2", "--ablate", "replay", "--out", dir.file("b"), "--cache",
                            dir.file("c")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = test::read_text(fs::path(dir.file("b")) / "bench.json");
  nlohmann::json doc;
  ASSERT_NO_THROW(doc = nlohmann::json::parse(text)) << text;
  ASSERT_EQ(doc["points"].size(), 2u);
  EXPECT_EQ(doc["points"][0]["variant"], "planned");
  EXPECT_EQ(doc["points"][1]["variant"], "no replay");
  EXPECT_TRUE(doc["points"][0]["error_target"].is_null());
  EXPECT_TRUE(doc["points"][0]["rel_rmse"].is_number());
  const std::string csv = test::read_text(fs::path(dir.file("b")) / "bench.csv");
  std::size_t columns = 1;
  for (char c : csv.substr(0, csv.find('\n'))) columns += c == ',';
  EXPECT_EQ(doc["points"][0].size(), columns);
}

}  // namespace
}  // namespace vkvol
