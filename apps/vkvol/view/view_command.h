// `vkvol view`: the interactive viewer. The same scene, flags and engine as `vkvol render`; input
// moves a ViewState (view_controller.h), frames are rendered reduced while the input moves and in
// full once it rests, and a session can be recorded and replayed, with or without a window.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "flags.h"
#include "render_command.h"

namespace vkvol::cli {

struct ViewOptions {
  RenderOptions render;  // the scene and every render flag the viewer takes
  std::optional<std::string> events;  // --events: replay this recording instead of live input
  std::optional<std::string> record;  // --record: write the session's input here on exit
  std::optional<std::string> frames;  // --frames: every frame shown, as DIR/frame_NNNN.png, and DIR/frames.csv
  bool offscreen = false;             // --offscreen: no window (needs --events)
  double budget_ms = 100.0;           // --frame-budget: what an interactive frame may take
  double refine_after_ms = 200.0;     // --refine-after: idle time before the full frame
  std::optional<int> interactive_slices;     // fixed instead of chosen from the budget
  std::optional<int> interactive_downscale;  // 1..4, fixed instead of chosen from the budget
  std::string screenshot = "vkvol_view_%03d.png";  // --screenshot: the "s" key's file, %d numbered
  std::vector<std::string> render_args;  // the words that are render's flags, for the screenshot's command line
};

Command view_command(ViewOptions& options);
int run_view(std::span<const std::string> args);

}  // namespace vkvol::cli
