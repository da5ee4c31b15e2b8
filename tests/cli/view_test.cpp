// `vkvol view` driven by a replayed recording, offscreen and in a window under Xvfb: which frames
// a session renders (reduced while input moves, full once it rests), that a screenshot is the
// image `vkvol render` writes for the printed command, that the window shows exactly the
// offscreen frames (resized, minimised and closed on the way) with validation silent, and the
// errors.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"
#include "vkvol/image.h"
#include "vkvol/transfer_function.h"

namespace vkvol {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kScene = {"--volume", "demo:cloud?n=32", "--size", "64x48", "--slices", "48",
                                         "--validate", "--interactive-slices", "16"};

// A drag, a light drag, panel edits (a transfer-function point added and recoloured, the light brighter, a clip
// plane), a screenshot, a resize, input while minimised, a restore, a close, and a key after the
// close that must not count.
const char* kEvents = R"({"events": [
  {"t": 10, "type": "press", "button": "left", "x": 20, "y": 20},
  {"t": 20, "type": "move", "x": 30, "y": 22},
  {"t": 30, "type": "move", "x": 40, "y": 25},
  {"t": 40, "type": "release", "button": "left", "x": 40, "y": 25},
  {"t": 250, "type": "press", "button": "left", "x": 30, "y": 20, "shift": true},
  {"t": 260, "type": "move", "x": 20, "y": 25},
  {"t": 270, "type": "move", "x": 10, "y": 30},
  {"t": 280, "type": "release", "button": "left", "x": 10, "y": 30},
  {"t": 450, "type": "edit", "what": "tf-add", "value": 0.5, "alpha": 0.9},
  {"t": 450, "type": "edit", "what": "tf-color", "index": 0, "color": [0.2, 0.5, 1.0]},
  {"t": 450, "type": "edit", "what": "light-intensity", "value": 20},
  {"t": 450, "type": "edit", "what": "clip-add"},
  {"t": 500, "type": "key", "key": "s"},
  {"t": 600, "type": "resize", "width": 80, "height": 40},
  {"t": 900, "type": "minimize"},
  {"t": 950, "type": "press", "button": "left", "x": 20, "y": 20, "shift": true},
  {"t": 960, "type": "move", "x": 5, "y": 30},
  {"t": 970, "type": "release", "button": "left", "x": 5, "y": 30},
  {"t": 1000, "type": "restore"},
  {"t": 1300, "type": "close"},
  {"t": 1400, "type": "key", "key": "+"}
]})";

struct FrameRow {
  std::string kind;
  int width = 0, height = 0, slices = 0;
  double t = 0.0;
};

std::vector<FrameRow> frame_rows(const std::string& csv_path) {
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<FrameRow> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string field;
    std::vector<std::string> f;
    while (std::getline(ss, field, ',')) f.push_back(field);
    if (f.size() < 7) continue;
    rows.push_back({f[2], std::stoi(f[3]), std::stoi(f[4]), std::stoi(f[5]), std::stod(f[1])});
  }
  return rows;
}

// The "vkvol render ..." part of the screenshot line, its -o pointed elsewhere.
std::string render_command_of(const std::string& out, const std::string& new_output) {
  const std::size_t at = out.find(": vkvol render ");
  if (at == std::string::npos) return "";
  std::string cmd = out.substr(at + 15, out.find('\n', at) - (at + 15));
  const std::size_t o = cmd.rfind(" -o ");
  return test::shell_quote(test::cli_path()) + " render --quiet " + cmd.substr(0, o) + " -o " +
         test::shell_quote(new_output);
}

// xvfb-run with a private display and a screen larger than any size a recording asks for. Its
// search for a free display starts at a number of this process's own, so two test processes that
// start at once (ctest -j) do not race for the same one.
std::string xvfb_run() {
  return "xvfb-run -a -n " + std::to_string(100 + ::getpid() % 800) + " -s '-screen 0 640x480x24' ";
}

test::CommandResult view(const test::TempDir& dir, const std::string& frames, bool window) {
  std::ofstream(dir.file("events.json")) << kEvents;
  std::string line = test::shell_quote(test::cli_path()) + " view";
  for (const std::string& a : kScene) line += " " + test::shell_quote(a);
  line += " --events " + test::shell_quote(dir.file("events.json")) + " --frames " + test::shell_quote(dir.file(frames)) +
          " --screenshot " + test::shell_quote(dir.file(frames + "_shot_%d.exr")) + " --exr-float";
  if (!window) return test::run_command(line + " --offscreen");
  return test::run_command(xvfb_run() + line);
}

TEST(View, OffscreenReplayRendersReducedWhileInputMovesAndFullOnceItRests) {
  test::TempDir dir;
  const auto r = view(dir, "frames", false);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<FrameRow> rows = frame_rows(dir.file("frames/frames.csv"));
  // Full at start; one interactive frame per moving batch; full 200 ms after the drag; the light
  // drag, the edits and the resize are changes (the screenshot is not), each sooner than 200 ms
  // after the one before; nothing while minimised; full on restore; nothing after the close.
  const std::vector<std::string> kinds = {"full",        "interactive", "interactive", "full",        "interactive",
                                          "interactive", "interactive", "interactive", "full",        "full"};
  ASSERT_EQ(rows.size(), kinds.size()) << test::read_text(dir.file("frames/frames.csv"));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].kind, kinds[i]) << "frame " << i;
    EXPECT_EQ(rows[i].slices, kinds[i] == "full" ? 48 : 16) << "frame " << i;
    EXPECT_TRUE(fs::exists(dir.file("frames/frame_000" + std::to_string(i) + ".png"))) << i;
  }
  EXPECT_EQ(rows[3].t, 230.0) << "the refinement falls 200 ms after the last move (the release changes nothing)";
  EXPECT_EQ(rows[4].t, 260.0);
  EXPECT_EQ(rows[6].width, 64);
  EXPECT_EQ(rows[7].width, 80);
  EXPECT_EQ(rows[7].height, 40);
  EXPECT_EQ(rows[8].t, 800.0);
  EXPECT_EQ(rows[9].t, 1000.0);
  EXPECT_FALSE(fs::exists(dir.file("frames/frame_0010.png")));
  EXPECT_NE(r.err.find("6 interactive frames"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("4 full frames"), std::string::npos) << r.err;
}

TEST(View, ScreenshotIsTheImageVkvolRenderWritesForThePrintedCommand) {
  test::TempDir dir;
  const auto r = view(dir, "frames", false);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir.file("frames_shot_1.exr"))) << r.out;
  const std::string command = render_command_of(r.out, dir.file("render.exr"));
  ASSERT_FALSE(command.empty()) << r.out;
  const auto rendered = test::run_command(command);
  ASSERT_EQ(rendered.exit_code, 0) << command << "\n" << rendered.err;
  EXPECT_EQ(test::read_text(dir.file("render.exr")), test::read_text(dir.file("frames_shot_1.exr")))
      << "bit for bit: " << command;
  // The drag moved the camera and the panel edited the function, the light and the clipping: the
  // command says so, with the edited function saved beside the screenshot.
  for (const char* flag : {"--camera-pos", "--tf", "--light-intensity 20", "--clip"})
    EXPECT_NE(command.find(flag), std::string::npos) << flag << ": " << command;
  auto saved = TransferFunction::load(dir.file("frames_shot_1.tf.json"));
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  EXPECT_EQ(saved->points.front().color, glm::dvec3(0.2, 0.5, 1.0));
}

// The same recording in a window: swapchain, blit and present, the window resized, minimised,
// restored and closed by the replay, validation (with synchronization validation) silent; every
// frame and the screenshot identical to the offscreen replay's.
TEST(View, WindowShowsExactlyTheOffscreenFrames) {
  ASSERT_EQ(test::run_command("command -v xvfb-run").exit_code, 0) << "xvfb-run is needed (tools/setup.sh installs xvfb)";
  test::TempDir dir;
  const auto off = view(dir, "off", false);
  ASSERT_EQ(off.exit_code, 0) << off.err;
  const auto win = view(dir, "win", true);
  ASSERT_EQ(win.exit_code, 0) << win.err;
  EXPECT_EQ(win.err.find("validation"), std::string::npos) << win.err;
  EXPECT_NE(win.err.find("swapchain made"), std::string::npos) << win.err;
  EXPECT_EQ(win.err.find("swapchain made 1 times"), std::string::npos) << "the resize recreates it: " << win.err;
  const auto rows = frame_rows(dir.file("win/frames.csv"));
  ASSERT_EQ(rows.size(), frame_rows(dir.file("off/frames.csv")).size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string name = "frame_000" + std::to_string(i) + ".png";
    ASSERT_TRUE(fs::exists(dir.file("win/" + name))) << name;
    EXPECT_EQ(test::read_text(dir.file("win/" + name)), test::read_text(dir.file("off/" + name))) << name;
  }
  EXPECT_EQ(test::read_text(dir.file("win_shot_1.exr")), test::read_text(dir.file("off_shot_1.exr")));
}

// A live session: real X input (xdotool) on the window, recorded; replaying the recording
// offscreen gives the same screenshot, bit for bit.
TEST(View, LiveInputRecordsAndReplaysToTheSameImage) {
  ASSERT_EQ(test::run_command("command -v xvfb-run && command -v xdotool").exit_code, 0)
      << "xvfb-run and xdotool are needed (tools/setup.sh installs them)";
  test::TempDir dir;
  const std::string vkvol = test::shell_quote(test::cli_path());
  const std::string scene = " --volume 'demo:cloud?n=32' --size 480x320 --slices 48";
  // The drag starts right of the panel (it covers the window's left 330 pixels).
  const std::string session =
      vkvol + " view" + scene + " --validate --record " + test::shell_quote(dir.file("rec.json")) + " --screenshot " +
      test::shell_quote(dir.file("live_%d.png")) + " >" + test::shell_quote(dir.file("live.out")) + " 2>" +
      test::shell_quote(dir.file("live.err")) +
      " & pid=$!; win=$(xdotool search --sync --name 'vkvol view'); "
      "xdotool mousemove --window $win 400 150 mousedown 1 mousemove --window $win 430 160 "
      "mousemove --window $win 450 170 mouseup 1; sleep 0.5; xdotool key --window $win s; sleep 0.5; "
      "xdotool key --window $win q; wait $pid";
  const auto live = test::run_command(xvfb_run() + "sh -c " + test::shell_quote(session));
  ASSERT_EQ(live.exit_code, 0) << live.err << test::read_text(dir.file("live.err"));
  ASSERT_TRUE(fs::exists(dir.file("live_1.png"))) << test::read_text(dir.file("live.err"));
  const std::string recording = test::read_text(dir.file("rec.json"));
  EXPECT_NE(recording.find("\"type\":\"press\""), std::string::npos) << recording;
  EXPECT_NE(recording.find("\"key\":\"s\""), std::string::npos) << recording;

  const auto replay = test::run_command(vkvol + " view --quiet" + scene + " --offscreen --events " +
                                        test::shell_quote(dir.file("rec.json")) + " --screenshot " +
                                        test::shell_quote(dir.file("replay_%d.png")));
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_EQ(test::read_text(dir.file("replay_1.png")), test::read_text(dir.file("live_1.png")));
  // The drag turned the view: the screenshot is not the starting view's image.
  ASSERT_EQ(test::run_command(vkvol + " render --quiet" + scene + " -o " + test::shell_quote(dir.file("start.png"))).exit_code, 0);
  EXPECT_NE(test::read_text(dir.file("start.png")), test::read_text(dir.file("live_1.png")));
}

// What the status line predicts for the full frame (its slicing error, estimated at start from
// frames at n/4, n/2 and n slices) is near its measured error against a 1024-slice frame.
TEST(View, PredictedErrorOfTheFullFrameIsNearTheMeasuredOne) {
  test::TempDir dir;
  std::ofstream(dir.file("close.json")) << R"({"events": [{"t": 0, "type": "close"}]})";
  const std::vector<std::string> scene = {"--volume", "demo:cloud?n=32", "--size", "64x48", "--precision", "32f"};
  const auto render = [&](int slices, const std::string& name) {
    std::vector<std::string> args = {"render", "--quiet", "--exr-float", "--slices", std::to_string(slices), "-o",
                                     dir.file(name)};
    args.insert(args.end(), scene.begin(), scene.end());
    EXPECT_EQ(test::run_vkvol(args).exit_code, 0);
    return *read_exr(dir.file(name));
  };
  const Image converged = render(1024, "converged.exr");
  for (int slices : {64, 128}) {
    std::vector<std::string> args = {"view", "--offscreen", "--events", dir.file("close.json"), "--slices",
                                     std::to_string(slices)};
    args.insert(args.end(), scene.begin(), scene.end());
    const auto r = test::run_vkvol(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string key = "slicing error is about ";
    const std::size_t at = r.err.find(key);
    ASSERT_NE(at, std::string::npos) << r.err;
    const double predicted = std::stod(r.err.substr(at + key.size())) / 100.0;
    const Image image = render(slices, "n.exr");
    double err = 0.0, ref = 0.0;
    for (std::size_t i = 0; i < image.rgba.size(); ++i) {
      if (i % 4 == 3) continue;
      err += std::pow(double(image.rgba[i]) - double(converged.rgba[i]), 2.0);
      ref += std::pow(double(converged.rgba[i]), 2.0);
    }
    const double measured = std::sqrt(err / ref);
    std::printf("[measured] %d slices: predicted %.2f %%, measured against 1024 slices %.2f %%\n", slices,
                100.0 * predicted, 100.0 * measured);
    EXPECT_GT(predicted, measured / 2.0) << slices;
    EXPECT_LT(predicted, measured * 2.0) << slices;
  }
}

TEST(View, NoDisplayIsOneClearLineBeforeAnythingLoads) {
  const auto r = test::run_command("env -u DISPLAY -u WAYLAND_DISPLAY " + test::shell_quote(test::cli_path()) +
                                   " view --volume 'demo:cloud?n=32'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("vkvol: error: vkvol view: cannot open a window: no display"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// In a session, a file that cannot be written and an edit that cannot apply are warnings: the
// session goes on.
TEST(View, FailedSaveAndRefusedEditDoNotEndTheSession) {
  test::TempDir dir;
  std::ofstream(dir.file("events.json")) << R"({"events": [
    {"t": 10, "type": "edit", "what": "tf-save", "name": "/nonexistent-dir/tf.json"},
    {"t": 20, "type": "edit", "what": "tf-remove", "index": 99},
    {"t": 30, "type": "edit", "what": "tf-save", "name": ")" + dir.file("saved.json") + R"("},
    {"t": 40, "type": "close"}]})";
  const auto r = test::run_vkvol({"view", "--volume", "demo:cloud?n=32", "--size", "64x48", "--slices", "32",
                                  "--offscreen", "--events", dir.file("events.json")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: transfer function not saved"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("warning: edit refused: tf-remove: no control point 99"), std::string::npos) << r.err;
  auto saved = TransferFunction::load(dir.file("saved.json"));
  EXPECT_TRUE(saved.ok()) << "the session went on to the next save";
}

TEST(View, BadInputIsRefused) {
  test::TempDir dir;
  std::ofstream(dir.file("bad.json")) << R"({"events": [{"t": 0, "type": "press", "button": "left", "x": 1}]})";
  const std::string cloud = "demo:cloud?n=32";
  struct Case {
    std::vector<std::string> args;
    int exit_code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"view", "--volume", cloud, "--offscreen"}, 2, "--offscreen needs --events"},
      {{"view", "--volume", cloud, "--offscreen", "--events", dir.file("bad.json")}, 1, "event 0: \"y\""},
      {{"view", "--volume", cloud, "--offscreen", "--events", dir.file("none.json")}, 1, "cannot read events file"},
      {{"view", "--volume", cloud, "--events", dir.file("bad.json"), "--record", dir.file("r.json")}, 2, "give one"},
      {{"view", "--volume", cloud, "--screenshot", dir.file("shot.png")}, 2, "--screenshot"},
      {{"view", "--volume", cloud, "--screenshot", dir.file("shot_%d.tiff")}, 2, "unsupported extension"},
      {{"view", "--volume", cloud, "--frame-budget", "0"}, 2, "--frame-budget: must be > 0"},
      {{"view", "--volume", cloud, "--interactive-downscale", "5"}, 2, "--interactive-downscale"},
      {{"view", "--volume", cloud, "-o", dir.file("x.png")}, 2, "unknown"},
      {{"view", "--volume", cloud, "--orbit", "3"}, 2, "unknown"},
      {{"view", "--volume", cloud, "--supersample", "2"}, 2, "--supersample"},
  };
  for (const Case& c : cases) {
    const auto r = test::run_vkvol(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args.back() << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir.file("r.json")));
}

}  // namespace
}  // namespace vkvol
