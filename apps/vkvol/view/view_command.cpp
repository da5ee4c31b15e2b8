#include "view/view_command.h"

#include <algorithm>

#include "exit_status.h"
#include "view/viewer.h"

namespace vkvol::cli {
namespace {

// Render flags that make no sense for an interactive session: outputs and turntables (the viewer
// writes screenshots and frames), the CPU renderers, and the one-shot plan and error modes.
constexpr const char* kNotForView[] = {"-o",          "--orbit",          "--orbit-axis",
                                       "--orbit-fixed-lights", "--orbit-degrees", "--reference",
                                       "--reference-step",     "--reference-light-rays", "--path-trace",
                                       "--path-depth",         "--explain-only",   "--error",
                                       "--progress"};

bool takes_value(const Command& c, const std::string& name) {
  for (const FlagGroup& g : c.groups)
    for (const Flag& f : g.flags)
      if (f.name == name) return !f.value.empty();
  return false;
}

}  // namespace

Command view_command(ViewOptions& o) {
  Command c = render_command(o.render);
  c.name = "view";
  c.usage = "vkvol view [SCENE.json|VOLUME] [options]";
  c.summary =
      "An interactive viewer on the same engine, scene and flags as vkvol render, in a window with a panel. "
      "Left-drag orbits, shift+left-drag moves the light, middle-drag pans, right-drag or the wheel zooms; keys 1-6 look at the six sides (the "
      "patient's for an oriented volume), t cycles the technique, p the precision, + and - change the slice count, "
      "s writes a screenshot (and prints the vkvol render command that writes the same image), r resets, h hides "
      "the panel, q or Esc quits. The panel shows the histogram under the transfer function (click adds a point, "
      "drag moves it, right-click removes it), presets and save, the light, phase g, translucency's blur, clip "
      "planes and the render plan. While input moves, frames are rendered reduced to fit --frame-budget; "
      "--refine-after later the full frame follows. The title shows the frame time.";
  for (FlagGroup& g : c.groups)
    std::erase_if(g.flags, [](const Flag& f) {
      return std::find(std::begin(kNotForView), std::end(kNotForView), f.name) != std::end(kNotForView);
    });
  const auto positive_ms = [](const char* name, double& target) {
    return [name, &target](std::string_view v) -> Result<void> {
      VKVOL_ASSIGN(const double ms, value::number(name, v));
      if (!(ms > 0.0)) return value::usage(std::string(name) + ": must be > 0 milliseconds");
      target = ms;
      return {};
    };
  };
  c.groups.push_back(
      {"Viewer",
       {
           flag::text("--events", "FILE", "replay this recording (vkvol view --record) instead of live input, then exit",
                      "live input", o.events),
           flag::text("--record", "FILE", "write the session's input to FILE on exit (JSON, replayable with --events)",
                      "off", o.record),
           flag::text("--frames", "DIR", "write every frame shown to DIR/frame_NNNN.png and a list to DIR/frames.csv",
                      "off", o.frames),
           flag::on("--offscreen", "no window: render the replayed frames only (needs --events)", o.offscreen),
           {"--frame-budget", "MS", "time an interactive frame may take; its slices and size are chosen from it", "100",
            positive_ms("--frame-budget", o.budget_ms)},
           {"--refine-after", "MS", "idle time after the last input before the full frame", "200",
            positive_ms("--refine-after", o.refine_after_ms)},
           {"--interactive-slices", "N", "slices of an interactive frame, instead of the budget's choice",
            "from --frame-budget",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--interactive-slices", v, 1, RenderSettings::kMaxSlices));
              o.interactive_slices = int(n);
              return {};
            }},
           {"--interactive-downscale", "N", "divide an interactive frame's sides by N (1 to 4), instead of the "
            "budget's choice", "from --frame-budget",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--interactive-downscale", v, 1, 4));
              o.interactive_downscale = int(n);
              return {};
            }},
           flag::text("--screenshot", "FILE", "the s key's file, .png or .exr, numbered by its %d", o.screenshot,
                      o.screenshot),
       }});
  return c;
}

int run_view(std::span<const std::string> args) {
  ViewOptions o;
  const Command command = view_command(o);
  std::vector<std::string> operands;
  if (const auto done = parse_or_exit(command, args, operands)) return *done;
  if (!operands.empty()) o.render.input = operands.front();
  // The words that are render's, for the screenshot's command line.
  static const Command viewer_only = [] {
    ViewOptions scratch;
    Command c = view_command(scratch);
    c.groups.erase(c.groups.begin(), c.groups.end() - 1);
    return c;
  }();
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string name = args[i].substr(0, args[i].find('='));
    bool mine = false;
    for (const Flag& f : viewer_only.groups.front().flags) mine = mine || f.name == name;
    if (mine) {
      if (name == args[i] && takes_value(viewer_only, name)) ++i;
      continue;
    }
    o.render_args.push_back(args[i]);
  }
  if (o.render.view && o.render.camera_dir)
    return fail("--view and --camera-dir both say where to look: give one", kExitUsage);
  if (o.render.light_dir && o.render.light_camera_dir)
    return fail("--light-dir (world) and --light-camera-dir (camera) both give the light's direction: give one",
                kExitUsage);
  if (o.offscreen && !o.events) return fail("--offscreen needs --events (there is no live input without a window)", kExitUsage);
  if (o.events && o.record) return fail("--record writes live input; --events replays a recording: give one", kExitUsage);
  if (auto r = frame_path(o.screenshot, 1); !r.ok()) return fail("--screenshot: " + r.error().message, kExitUsage);
  if (auto r = check_output_path(*frame_path(o.screenshot, 1)); !r.ok())
    return fail("--screenshot: " + r.error().message, kExitUsage);
  Scene read;
  if (const auto failed = read_scene(o.render, "vkvol view", read)) return *failed;
  return run_viewer(o, read);
}

}  // namespace vkvol::cli
