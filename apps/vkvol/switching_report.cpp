#include "switching_report.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string_view>

#include "exit_status.h"
#include "measures.h"
#include "transfer_flags.h"
#include "vkvol/engine.h"
#include "vkvol/image.h"
#include "vkvol/output.h"
#include "vkvol/reference.h"
#include "vkvol/scene.h"
#include "vkvol/volume_io.h"

namespace vkvol::cli {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Checks across flags, once all are read.
Result<void> check(const SwitchingReportOptions& o) {
  if (!(o.step_deg > 0.0)) return value::usage("--step: must be > 0");
  if (!(o.to_deg > o.from_deg)) return value::usage("--to must be greater than --from");
  if ((o.to_deg - o.from_deg) / o.step_deg > 100000.0) return value::usage("--step: more than 100000 frames");
  if (!o.strip_path.empty() && std::filesystem::path(o.strip_path).extension() != ".png")
    return value::usage("--strip: expected a .png path, got '" + o.strip_path + "'");
  return {};
}

// View direction at `deg` about `axis`: about y from −z towards +x, about x from −z towards +y,
// about z from +x towards +y. Each sweep passes the z→x, z→y or x→y stack switch at 45°.
glm::dvec3 sweep_direction(int axis, double deg) {
  const double r = deg * kPi / 180.0, c = std::cos(r), s = std::sin(r);
  if (axis == 1) return {s, 0.0, -c};
  if (axis == 0) return {0.0, s, -c};
  return {c, s, 0.0};
}

// The stack the engine uses for this view (the same rule as slicing::choose_stack_axis, which the
// CLI cannot include): largest |component|, ties within 1e-9 preferring x, then y.
char stack_name(glm::dvec3 d) {
  const glm::dvec3 a = glm::abs(d);
  const double tie = std::max({a.x, a.y, a.z}) * (1.0 - 1e-9);
  return a.x >= tie ? 'x' : a.y >= tie ? 'y' : 'z';
}

struct Frame {
  double angle = 0.0;
  char stack = 'z';
  Image axis, view, reference;
  double axis_diff = NAN, view_diff = NAN, axis_err = 0.0, view_err = 0.0;
  double axis_gpu_ms = 0.0, view_gpu_ms = 0.0;
  int slices = 0;
};

// Pastes `image` into `strip` at tile (col, row).
void paste(Image& strip, const Image& image, int col, int row) {
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      strip.set_pixel(col * image.width + x, row * image.height + y, image.pixel(x, y));
}

}  // namespace

Command switching_report_command(SwitchingReportOptions& o) {
  Command c{"switching-report", "vkvol switching-report [SCENE.json] [options]",
      "Axis- vs view-aligned across a stack switch. Sweeps the camera about an axis across an axis-aligned stack "
      "switch (45°) and prints per frame the stack, the frame-to-frame difference (relative RMSE to the previous "
      "frame) and the error against the CPU reference (relative RMSE) of axis-aligned and view-aligned slicing at "
      "the same slice count; then both techniques' render times. The scene gives volume, transfer function, "
      "projection and fov; its camera direction is replaced by the sweep."};
  const auto degrees = [](const char* flag, double& out) {
    return [flag, &out](std::string_view v) -> Result<void> {
      VKVOL_ASSIGN(out, value::number(flag, v));
      return {};
    };
  };
  c.groups.push_back(
      {"",
       {
           flag::text("--volume", "FILE|demo:NAME", "volume", "the scene's, else demo:cloud", o.volume),
           flag::text("--tf", "FILE", "transfer function JSON", "the scene's, else the warm ramp", o.tf_path),
           {"--from", "DEG", "first angle", format_number(o.from_deg), degrees("--from", o.from_deg)},
           {"--to", "DEG", "last angle", format_number(o.to_deg), degrees("--to", o.to_deg)},
           {"--step", "DEG", "angle step", format_number(o.step_deg), degrees("--step", o.step_deg)},
           {"--axis", "x|y|z", "rotation axis: y turns -z to +x, x turns -z to +y, z turns +x to +y",
            std::string(1, char('x' + o.axis)),
            [&o](std::string_view v) -> Result<void> {
              if (v != "x" && v != "y" && v != "z")
                return value::usage("--axis: expected x, y or z, got '" + std::string(v) + "'");
              o.axis = v[0] - 'x';
              return {};
            }},
           {"--slices", "N",
            "axis-aligned slice count (rule in docs/AXIS_ALIGNED.md); view-aligned gets the count axis-aligned drew",
            "0 (every voxel plane)",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--slices", v, 0, RenderSettings::kMaxSlices));
              o.slices = int(n);
              return {};
            }},
           flag::size("--size", "sweep image size", format_size(o.size), o.size),
           flag::reference_step("reference ray-march step", "0 (a quarter voxel)", o.reference_step),
           flag::precision("eye buffer format", "32f", o.precision),
           flag::text("--strip", "OUT.png",
                      "frames around the first switch: rows axis-aligned, view-aligned, reference; 3 frames before "
                      "the switch, 3 from it",
                      "none", o.strip_path),
           flag::text("--csv", "OUT.csv", "the per-frame table as CSV", "none", o.csv_path),
           flag::size("--timing-size", "image size of the timing runs", format_size(o.timing_size), o.timing_size),
           {"--timing-repeats", "N", "timed renders per technique at the middle angle; 0: none",
            std::to_string(o.timing_repeats),
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--timing-repeats", v, 0, 1000));
              o.timing_repeats = int(n);
              return {};
            }},
           flag::device(o.device),
       }});
  return c;
}

int run_switching_report(std::span<const std::string> args) {
  SwitchingReportOptions o;
  const Command command = switching_report_command(o);
  std::vector<std::string> operands;
  if (const auto done = parse_or_exit(command, args, operands)) return *done;
  if (!operands.empty()) o.scene_path = operands.front();
  if (auto r = check(o); !r.ok()) return fail(r.error(), kExitUsage);

  Scene scene;
  if (!o.scene_path.empty()) {
    auto loaded = load_scene_file(o.scene_path);
    if (!loaded.ok()) return fail(loaded.error());
    scene = std::move(loaded).value();
  }
  if (o.volume) scene.volume = *o.volume;
  auto loaded = load_volume(scene.volume, scene.load);
  if (!loaded.ok()) return fail(loaded.error());
  const Volume volume = std::move(loaded).value();
  if (o.tf_path) {
    if (auto r = set_transfer_function(*o.tf_path, scene); !r.ok()) return fail(r.error());
  }
  auto resolved = resolve_scene(scene, volume);
  if (!resolved.ok()) return fail(resolved.error());
  const TransferFunction tf = resolved->tf;

  EngineOptions engine_options;
  engine_options.device = o.device;
  auto engine = Engine::create(engine_options);
  if (!engine.ok()) return fail(engine.error());
  if (auto r = engine->set_volume(volume); !r.ok()) return fail(r.error());

  RenderSettings settings = resolved->settings;
  settings.technique = Technique::ViewAligned;  // emission-absorption, as both slicings here and their reference
  settings.width = o.size.x;
  settings.height = o.size.y;
  settings.sample_distance_world = 0.0;
  settings.slices = o.slices > 0 ? o.slices : RenderSettings::kMaxSlices;  // max: every voxel plane
  settings.precision = o.precision.value_or(Precision::Float32);
  ReferenceOptions ref_options;
  ref_options.step_world = o.reference_step;
  const Box box = volume.bounds();

  auto camera_at = [&](double deg, glm::ivec2 image) {
    Camera camera = Camera::fit(box, sweep_direction(o.axis, deg), scene.camera.projection,
                                double(image.x) / image.y, scene.camera.fov_y_deg);
    camera.up = glm::dvec3(0.0);
    camera.up[o.axis] = 1.0;  // the rotation axis is perpendicular to every view of the sweep
    return camera;
  };
  // Renders axis-aligned, then view-aligned with the slice count axis-aligned drew.
  auto render_pair = [&](const Camera& camera, RenderSettings s, Frame& f) -> Result<void> {
    RenderStats stats;
    s.technique = Technique::AxisAligned;
    VKVOL_ASSIGN(f.axis, engine->render(tf, camera, s, &stats));
    f.axis_gpu_ms = stats.gpu_ms;
    f.slices = stats.slices;
    s.technique = Technique::ViewAligned;
    s.slices = std::max(1, stats.slices);
    VKVOL_ASSIGN(f.view, engine->render(tf, camera, s, &stats));
    f.view_gpu_ms = stats.gpu_ms;
    return {};
  };

  const int count = int(std::floor((o.to_deg - o.from_deg) / o.step_deg + 1e-9)) + 1;
  const glm::ivec3 d = volume.dims();
  const std::uint64_t texture_bytes = std::uint64_t(volume.voxel_count()) * voxel_size_bytes(volume.type());
  std::cout << "switching report: " << scene.volume << " " << d.x << "x" << d.y << "x" << d.z << ", " << count
            << " frames " << o.from_deg << "°.." << o.to_deg << "° step " << o.step_deg << "° about "
            << char('x' + o.axis) << ", " << o.size.x << "x" << o.size.y << ", "
            << (scene.camera.projection == Projection::Perspective ? "perspective" : "orthographic") << ", device "
            << engine->device().name << "\n"
            << "axis-aligned stacks: " << 3 * texture_bytes << " bytes\n"
            << "diff: relative RMSE to the previous frame; err: relative RMSE to the reference\n";
  std::printf("%8s %5s %6s %11s %11s %11s %11s\n", "angle", "stack", "slices", "axis diff", "view diff", "axis err",
              "view err");

  std::vector<Frame> frames;
  frames.reserve(std::size_t(count));
  for (int i = 0; i < count; ++i) {
    Frame f;
    f.angle = o.from_deg + i * o.step_deg;
    const Camera camera = camera_at(f.angle, o.size);
    f.stack = stack_name(camera.view_dir());
    if (auto r = render_pair(camera, settings, f); !r.ok()) return fail(r.error());
    auto ref = render_reference(volume, tf, camera, settings, ref_options);
    if (!ref.ok()) return fail(ref.error());
    f.reference = std::move(ref).value();
    f.axis_err = compare_images(f.axis, f.reference).relative_rmse;
    f.view_err = compare_images(f.view, f.reference).relative_rmse;
    if (!frames.empty()) {
      f.axis_diff = compare_images(f.axis, frames.back().axis).relative_rmse;
      f.view_diff = compare_images(f.view, frames.back().view).relative_rmse;
    }
    std::printf("%8.2f %5c %6d %11.3e %11.3e %11.3e %11.3e%s\n", f.angle, f.stack, f.slices, f.axis_diff, f.view_diff,
                f.axis_err, f.view_err, !frames.empty() && frames.back().stack != f.stack ? "  <- stack switch" : "");
    std::fflush(stdout);
    frames.push_back(std::move(f));
  }

  // Summary: each switch's step against the median step of the sweep.
  std::vector<double> axis_steps, view_steps;
  std::vector<std::size_t> switches;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    if (frames[i].stack != frames[i - 1].stack) {
      switches.push_back(i);
    } else {
      axis_steps.push_back(frames[i].axis_diff);
      view_steps.push_back(frames[i].view_diff);
    }
  }
  const double axis_median = median(axis_steps), view_median = median(view_steps);
  if (switches.empty()) std::cout << "no stack switch in the sweep\n";
  for (std::size_t s : switches) {
    std::printf("switch %c->%c between %.2f° and %.2f°: step / median step: axis-aligned %.1f, view-aligned %.2f\n",
                frames[s - 1].stack, frames[s].stack, frames[s - 1].angle, frames[s].angle,
                frames[s].axis_diff / axis_median, frames[s].view_diff / view_median);
  }
  auto worst = [&](double Frame::*err) {
    return std::max_element(frames.begin(), frames.end(),
                            [&](const Frame& a, const Frame& b) { return a.*err < b.*err; });
  };
  const auto axis_worst = worst(&Frame::axis_err), view_worst = worst(&Frame::view_err);
  std::printf("largest error: axis-aligned %.3e at %.2f°, view-aligned %.3e at %.2f°\n", axis_worst->axis_err,
              axis_worst->angle, view_worst->view_err, view_worst->angle);

  if (!o.csv_path.empty()) {
    std::ostringstream csv;
    csv << "angle_deg,stack,slices,axis_diff,view_diff,axis_err,view_err,axis_gpu_ms,view_gpu_ms\n";
    for (const Frame& f : frames)
      csv << f.angle << "," << f.stack << "," << f.slices << "," << f.axis_diff << "," << f.view_diff << ","
          << f.axis_err << "," << f.view_err << "," << f.axis_gpu_ms << "," << f.view_gpu_ms << "\n";
    if (auto r = write_text_file(o.csv_path, csv.str()); !r.ok()) return fail(r.error());
    std::cout << "wrote " << o.csv_path << "\n";
  }
  if (!o.strip_path.empty()) {
    const std::size_t centre = switches.empty() ? frames.size() / 2 : switches.front();
    const std::size_t first = centre >= 3 ? centre - 3 : 0;
    const std::size_t last = std::min(frames.size(), first + 6);
    Image strip(int(last - first) * o.size.x, 3 * o.size.y);
    for (std::size_t i = first; i < last; ++i) {
      paste(strip, frames[i].axis, int(i - first), 0);
      paste(strip, frames[i].view, int(i - first), 1);
      paste(strip, frames[i].reference, int(i - first), 2);
    }
    if (auto r = write_image(o.strip_path, strip); !r.ok()) return fail(r.error());
    std::printf("wrote %s: frames %.2f°..%.2f°, rows axis-aligned, view-aligned, reference\n", o.strip_path.c_str(),
                frames[first].angle, frames[last - 1].angle);
  }

  if (o.timing_repeats > 0) {
    RenderSettings timing = settings;
    timing.width = o.timing_size.x;
    timing.height = o.timing_size.y;
    const Camera camera = camera_at(0.5 * (o.from_deg + o.to_deg), o.timing_size);
    Frame warm;
    if (auto r = render_pair(camera, timing, warm); !r.ok()) return fail(r.error());
    double axis_ms = 0.0, view_ms = 0.0;
    for (int i = 0; i < o.timing_repeats; ++i) {
      Frame f;
      if (auto r = render_pair(camera, timing, f); !r.ok()) return fail(r.error());
      axis_ms += f.axis_gpu_ms;
      view_ms += f.view_gpu_ms;
    }
    axis_ms /= o.timing_repeats;
    view_ms /= o.timing_repeats;
    std::printf("render time at %dx%d, %d slices each, mean of %d (GPU timestamps): axis-aligned %.2f ms, "
                "view-aligned %.2f ms (axis/view %.2f)\n",
                timing.width, timing.height, warm.slices, o.timing_repeats, axis_ms, view_ms,
                view_ms > 0.0 ? axis_ms / view_ms : 0.0);
  }
  return kExitOk;
}

}  // namespace vkvol::cli
