#include "render_command.h"

#include <unistd.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>

#include "exit_status.h"
#include "progress.h"
#include "plan_report.h"
#include "vkvol/diagnostics.h"
#include "vkvol/engine.h"
#include "vkvol/error_target.h"
#include "vkvol/image.h"
#include "vkvol/limits.h"
#include "vkvol/reference.h"
#include "vkvol/scene.h"
#include "vkvol/volume_io.h"

namespace vkvol::cli {
namespace {

namespace fs = std::filesystem;

class Stopwatch {
 public:
  double ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string technique_list() {
  std::string list;
  for (Technique t : all_techniques()) list += (list.empty() ? "" : ", ") + std::string(to_string(t));
  return list;
}

std::string demo_list() {
  std::string list;
  for (std::string_view d : demo_volume_names()) list += (list.empty() ? "demo:" : ", demo:") + std::string(d);
  return list;
}

glm::dmat3 rotation(glm::dvec3 axis, double degrees) {
  return glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(degrees), glm::normalize(axis)));
}

// The camera turned by `degrees` about `axis` through its target; up turns with it.
Camera orbit_camera(const Camera& c, glm::dvec3 axis, double degrees) {
  const glm::dmat3 r = rotation(axis, degrees);
  Camera out = c;
  out.position = c.target + r * (c.position - c.target);
  out.up = r * c.up;
  return out;
}

// World-space lights turned the same way about the same centre, as if the volume turned on a
// turntable under camera and lights; camera-space lights follow the camera by themselves.
std::vector<Light> orbit_lights(std::vector<Light> lights, glm::dvec3 centre, glm::dvec3 axis, double degrees) {
  const glm::dmat3 r = rotation(axis, degrees);
  for (Light& l : lights) {
    if (l.space != LightSpace::World) continue;
    l.direction = r * l.direction;
    l.position = centre + r * (l.position - centre);
  }
  return lights;
}

// Flags override the scene; a flag that changes how the camera is placed drops the scene's
// explicit look-at so the two never mix.
void apply_flags(const RenderOptions& o, Scene& scene) {
  if (o.volume) scene.volume = *o.volume;
  o.volume_flags.apply_to(scene.load);
  if (o.technique) scene.render.technique = *o.technique;
  if (o.slices) scene.render.slices = *o.slices;
  if (o.supersample) scene.render.supersample = *o.supersample;
  if (o.sample_distance) scene.render.sample_distance_world = *o.sample_distance;
  if (o.size) {
    scene.render.width = o.size->x;
    scene.render.height = o.size->y;
  }
  if (o.background) scene.render.background = *o.background;
  if (o.precision) scene.render.precision = *o.precision;
  if (o.preintegration) scene.render.preintegration = *o.preintegration;
  if (o.exr_float) scene.exr_float = true;
  CameraSpec& cam = scene.camera;
  if (o.camera_dir || o.view) {
    cam.direction = o.camera_dir;
    cam.view = o.view;
    if (!o.camera_pos) cam.position.reset();
    if (!o.camera_target) cam.target.reset();
  }
  if (o.camera_pos) cam.position = *o.camera_pos;
  if (o.camera_target) cam.target = *o.camera_target;
  if (o.camera_up) cam.up = *o.camera_up;
  if (o.fov_deg) cam.fov_y_deg = *o.fov_deg;
  if (o.ortho) cam.projection = Projection::Orthographic;
  if (o.ortho_height) cam.ortho_height = *o.ortho_height;
  if (o.light_buffer) {
    scene.render.light_buffer_width = o.light_buffer->x;
    scene.render.light_buffer_height = o.light_buffer->y;
  }
  if (o.phase_g) scene.render.phase_g = *o.phase_g;
  if (o.termination_opacity) scene.render.termination_opacity = *o.termination_opacity;
  if (o.crop || o.crop_voxels) {
    scene.render.crop = o.crop;
    scene.crop_voxels = o.crop_voxels;
  }
  if (!o.clip_planes.empty()) scene.render.clip_planes = o.clip_planes;
  if (o.light_dir || o.light_camera_dir || o.light_pos || o.light_color || o.light_intensity) {
    Light light = scene.lights.empty() ? camera_key_light() : scene.lights.front();
    if (o.light_dir || o.light_camera_dir) {
      light.type = LightType::Directional;
      light.space = o.light_dir ? LightSpace::World : LightSpace::Camera;
      light.direction = o.light_dir ? *o.light_dir : *o.light_camera_dir;
    }
    if (o.light_pos) {
      light.type = LightType::Point;
      light.space = LightSpace::World;
      light.position = *o.light_pos;
    }
    if (o.light_color) light.color = *o.light_color;
    if (o.light_intensity) light.intensity = *o.light_intensity;
    scene.lights.assign(1, light);
  }
}

// Flags the chosen technique does not read: said once, so a silent no-op is never mistaken for
// an effect.
void warn_ignored_flags(const RenderOptions& o, Technique technique) {
  if (is_lit(technique) || o.light_flags_given.empty()) return;
  std::string flags;
  for (const std::string& f : o.light_flags_given) flags += (flags.empty() ? "" : ", ") + f;
  warn(std::string(to_string(technique)) + " renders emission and absorption only and ignores " + flags +
       " (use --technique half-angle or translucent for lighting)");
}

// The volume itself given as the positional argument, as `paraview FILE` would take it: decided
// by the name (.json is a scene, a volume extension or demo:NAME a volume), or a directory (DICOM).
bool input_is_volume(const std::string& input) {
  std::error_code ec;
  return is_volume_source(input) || fs::is_directory(input, ec);
}

}  // namespace

// Everything about an output path that can fail is checked before the slow work starts.
Result<void> check_output_path(const std::string& path) {
  const fs::path p(path);
  const std::string ext = lower(p.extension().string());
  if (ext != ".png" && ext != ".exr")
    return make_error(ErrorCode::InvalidArgument, "output '" + path + "': unsupported extension (expected .png or .exr)");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) return make_error(ErrorCode::Io, "output '" + path + "': directory '" + dir.string() + "' does not exist");
  if (!fs::is_directory(st)) return make_error(ErrorCode::Io, "output '" + path + "': '" + dir.string() + "' is not a directory");
  if (::access(dir.c_str(), W_OK) != 0)
    return make_error(ErrorCode::Io, "output '" + path + "': directory '" + dir.string() + "' is not writable");
  const fs::file_status target = fs::status(p, ec);
  if (fs::is_directory(target)) return make_error(ErrorCode::Io, "output '" + path + "' is a directory");
  if (fs::exists(target) && !fs::is_regular_file(target))
    return make_error(ErrorCode::Io, "output '" + path + "' exists and is not a regular file");
  return {};
}

// `pattern` with its one printf-style integer conversion (%d, %3d, %03d) replaced by `frame`;
// "%%" is a percent sign. Any other use of % is an error, so a typo does not overwrite one file
// N times.
Result<std::string> frame_path(const std::string& pattern, int frame) {
  std::string out;
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      out += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    const bool zero = j < pattern.size() && pattern[j] == '0';
    if (zero) ++j;
    int width = 0;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])) && width < 100)
      width = width * 10 + (pattern[j++] - '0');
    if (j >= pattern.size() || pattern[j] != 'd')
      return make_error(ErrorCode::InvalidArgument,
                        "output '" + pattern + "': '%' must start %d, %03d or the like, or be written %%");
    std::string digits = std::to_string(frame);
    if (int(digits.size()) < width) digits.insert(0, std::size_t(width) - digits.size(), zero ? '0' : ' ');
    out += digits;
    ++conversions;
    i = j;
  }
  if (conversions != 1)
    return make_error(ErrorCode::InvalidArgument, "output '" + pattern + "': a numbered output needs one frame number in "
                                                  "its name, e.g. frames/f_%03d.png");
  return out;
}

std::optional<int> read_scene(const RenderOptions& o, const std::string& command, Scene& scene) {
  scene = Scene{};
  if (!o.input.empty()) {
    if (lower(fs::path(o.input).extension().string()) == ".json") {
      auto loaded = load_scene_file(o.input);
      if (!loaded.ok()) return fail(loaded.error());
      scene = std::move(loaded).value();
    } else if (input_is_volume(o.input)) {
      if (o.volume) return fail(command + ": give the volume once: as the argument or with --volume", kExitUsage);
      scene.volume = o.input;
    } else {
      return fail(command + ": '" + o.input + "' is neither a scene (.json) nor a volume (a volume extension, a "
                  "DICOM directory or demo:NAME)", kExitUsage);
    }
  }
  for (const std::string& w : scene.warnings) warn(w);
  apply_flags(o, scene);
  if (auto r = o.transfer.apply_to(scene); !r.ok())
    return fail(r.error(), r.error().code == ErrorCode::InvalidArgument ? kExitUsage : kExitFailure);
  if (auto r = scene.render.validate(); !r.ok()) return fail(r.error());
  if (o.camera_pos && o.camera_target && *o.camera_pos == *o.camera_target)
    return fail("--camera-pos and --camera-target must differ", kExitUsage);
  return std::nullopt;
}

std::optional<int> load_scene_volume(const RenderOptions& o, const Scene& scene, LoadedScene& out) {
  const Stopwatch load_time;
  auto loaded = load_volume(scene.volume, scene.load);
  if (!loaded.ok()) return fail(loaded.error());
  out.volume = std::move(loaded).value();
  if (!o.quiet) {
    const glm::ivec3 d = out.volume.dims();
    std::cerr << "vkvol: loaded " << scene.volume << ": " << d.x << "x" << d.y << "x" << d.z << " "
              << to_string(out.volume.type()) << " in " << static_cast<long>(load_time.ms()) << " ms\n";
  }
  // The transfer function, camera and lights for this volume: the scene's, else chosen from the
  // data (its histogram and orientation).
  auto resolved = resolve_scene(scene, out.volume);
  if (!resolved.ok()) return fail(resolved.error());
  out.resolved = std::move(resolved).value();
  out.scene = scene;
  out.scene.lights = out.resolved.lights;
  out.scene.render = out.resolved.settings;  // a voxel crop now in world units
  if (!o.quiet) std::cerr << "vkvol: transfer function: " << out.resolved.tf_source << "\n";
  return std::nullopt;
}

namespace {

int render(const RenderOptions& o) {
  const bool verbose = !o.quiet;
  const Stopwatch total;

  Scene read;
  if (const auto failed = read_scene(o, "vkvol render", read)) return *failed;
  const std::vector<std::string> outputs =
      o.outputs.empty() ? (read.output.empty() ? std::vector<std::string>{} : std::vector<std::string>{read.output})
                        : o.outputs;
  if (o.explain && o.reference) return fail("--explain needs the GPU renderer, not --reference", kExitUsage);
  if (o.explain && o.path_trace) return fail("--explain needs the GPU renderer, not --path-trace", kExitUsage);
  if (outputs.empty() && !o.explain_only)
    return fail("no output file: pass -o OUT.png|OUT.exr (or \"output\" in the scene)", kExitUsage);
  // With --orbit every output is a pattern: frame k's files, k = 0 .. N - 1.
  const int frames = o.orbit.value_or(1);
  std::vector<std::vector<std::string>> frame_outputs(static_cast<std::size_t>(frames));
  for (int k = 0; k < frames; ++k) {
    for (const std::string& output : outputs) {
      if (!o.orbit) {
        frame_outputs[std::size_t(k)].push_back(output);
        continue;
      }
      auto path = frame_path(output, k);
      if (!path.ok()) return fail(path.error(), o.outputs.empty() ? kExitFailure : kExitUsage);
      frame_outputs[std::size_t(k)].push_back(*path);
    }
  }
  for (const std::string& output : frame_outputs.front()) {
    if (auto r = check_output_path(output); !r.ok()) {
      // A bad -o is a usage error; a bad "output" in the scene file is the file's problem.
      const bool from_flag = !o.outputs.empty();
      return fail(r.error(), from_flag && r.error().code == ErrorCode::InvalidArgument ? kExitUsage : kExitFailure);
    }
  }
  warn_ignored_flags(o, read.render.technique);

  LoadedScene loaded;
  if (const auto failed = load_scene_volume(o, read, loaded)) return *failed;
  Scene& scene = loaded.scene;
  const Volume& volume = loaded.volume;
  const TransferFunction& tf = loaded.resolved.tf;
  const Camera& camera = loaded.resolved.camera;
  RenderSettings& settings = scene.render;  // --error replaces slices, precision and light buffer

  // Frame k of an orbit turns the camera by k/N of the orbit about the axis. World lights turn
  // with it unless --orbit-fixed-lights (a turntable turns the volume under them); camera-space
  // lights follow the camera anyway, the engine placing them for each frame's camera.
  glm::dvec3 orbit_axis = camera.up;
  if (o.orbit_axis == "x") orbit_axis = {1.0, 0.0, 0.0};
  if (o.orbit_axis == "y") orbit_axis = {0.0, 1.0, 0.0};
  if (o.orbit_axis == "z") orbit_axis = {0.0, 0.0, 1.0};
  const auto camera_of = [&](int k) {
    return o.orbit ? orbit_camera(camera, orbit_axis, o.orbit_degrees * double(k) / double(frames)) : camera;
  };
  const auto lights_of = [&](int k) {
    return o.orbit && !o.orbit_fixed_lights
               ? orbit_lights(scene.lights, camera.target, orbit_axis, o.orbit_degrees * double(k) / double(frames))
               : scene.lights;
  };

  const Stopwatch render_time;
  std::string where;
  double gpu_ms = 0.0;
  std::optional<Engine> engine;
  std::optional<glm::ivec3> bricks;  // sort-last on this device (vkvol/bricks.h)
  std::atomic<std::uint64_t> messages{0};
  std::mutex print_mutex;
  std::function<Result<Image>(int)> render_frame;
  double path_noise = 0.0;  // the path tracer's estimate, largest over frames
  if (o.path_trace > 0) {
    where = "the CPU";
    render_frame = [&](int k) -> Result<Image> {
      Progress rows("path tracing", double(settings.height) * settings.supersample,
                    {.quiet = o.quiet || frames > 1, .delay_seconds = o.progress_now ? 0.0 : 0.5});
      MultipleScatteringOptions mc;
      mc.samples_per_pixel = o.path_trace;
      mc.max_depth = o.path_depth;
      mc.on_progress = [&](int done, int height) {
        rows.update(double(done), std::to_string(done) + " of " + std::to_string(height) + " rows");
      };
      const std::vector<Light> lights = lights_of(k);
      VKVOL_ASSIGN(MultipleScatteringImage traced,
                   render_multiple_scattering(volume, tf, camera_of(k), lights, settings, mc));
      path_noise = std::max(path_noise, traced.relative_noise);
      return std::move(traced.image);
    };
  } else if (o.reference) {
    where = "the CPU";
    render_frame = [&](int k) -> Result<Image> {
      // Rows as they finish; an orbit reports frames instead.
      Progress rows("reference", double(settings.height),
                    {.quiet = o.quiet || frames > 1, .delay_seconds = o.progress_now ? 0.0 : 0.5});
      ReferenceOptions ref;
      ref.step_world = o.reference_step;
      ref.light_rays = o.reference_light_rays;
      ref.on_light_grid = [&, k](int rays, std::size_t values) {
        if (verbose && k == 0)
          std::cerr << "vkvol: reference light grid " << rays << " x " << rays << " rays, "
                    << format_number(std::round(double(values) * 40.0 / double(1 << 20)) / 10.0) << " MiB\n";
      };
      ref.on_progress = [&](int done, int height) {
        rows.update(double(done), std::to_string(done) + " of " + std::to_string(height) + " rows");
      };
      return render_reference(volume, tf, camera_of(k), lights_of(k), settings, ref);
    };
  } else {
    EngineOptions engine_options;
    engine_options.device = o.device;
    engine_options.validate = o.validate;
    engine_options.on_validation_message = [&](const std::string& message) {
      ++messages;
      const std::lock_guard<std::mutex> lock(print_mutex);
      std::cerr << "vkvol: validation: " << message << "\n";
    };
    auto created = Engine::create(engine_options);
    if (!created.ok()) return fail(created.error());
    engine.emplace(std::move(created).value());
    // Bricks where asked for, or where the volume exceeds the 3D image limit (no brick stores more).
    const int limit = int(std::min<std::uint64_t>(engine->device().max_image_dimension_3d,
                                                   std::uint64_t(o.texture_limit.value_or(1 << 30))));
    bricks = bricks_within(volume.dims(), limit, ghost_voxels(tf, settings, volume.dims(), volume.spacing()), o.bricks.value_or(glm::ivec3(1)));
    if (*bricks == glm::ivec3(1)) bricks.reset();
    if (bricks && verbose)
      std::cerr << "vkvol: " << bricks->x << "x" << bricks->y << "x" << bricks->z << " bricks of at most " << limit
                << " voxels a side, rendered in turn\n";
    if (bricks) {
      // Bricks draw view-aligned, half-angle or translucent slicing and are planned per brick:
      // refused before anything asks the engine for the whole volume's plan.
      const std::string who =
          o.bricks ? std::string("--bricks: bricks")
                   : "the volume exceeds " +
                         (o.texture_limit ? "--texture-limit " + std::to_string(limit)
                                          : "the device's 3D image limit (" + std::to_string(limit) + ")") +
                         " and is split into bricks, which";
      const int code = o.bricks ? kExitUsage : kExitFailure;
      if (settings.technique == Technique::AxisAligned)
        return fail(who + " render view-aligned, half-angle or translucent slicing, not axis-aligned", code);
      if (o.error_target || o.explain) return fail(who + " exclude --error and --explain", code);
    } else if (auto r = engine->set_volume(volume); !r.ok()) {
      return fail(r.error());
    }
    EngineTuning tuning;
    tuning.prune = !o.no_prune;
    set_tuning(*engine, tuning);
    if (o.error_target) {
      // Calibration progress only once it has taken long enough to be worth a line.
      const Stopwatch calibration;
      ErrorTargetOptions eto;
      if (verbose)
        eto.on_progress = [&](const std::string& what) {
          if (calibration.ms() > 1000.0) std::cerr << "vkvol: " << what << "\n";
        };
      auto choice = choose_for_error(*engine, volume, tf, camera, scene.lights, settings, *o.error_target, eto);
      if (!choice.ok()) return fail(choice.error());
      settings = choice->settings;
      // Not reachable is not a failure: the best settings found still render, with a warning.
      if (!choice->reachable) warn("--error: " + choice->warning);
      if (verbose) std::cerr << "vkvol: --error " << *o.error_target << ": " << describe(*choice) << "\n";
      if (o.explain) std::cout << "error target: " << describe(*choice) << "\n";
    }
    if (!bricks && (o.explain || settings.technique == Technique::Translucent)) {
      auto plan = engine->plan(tf, camera, scene.lights, settings);
      if (!plan.ok()) return fail(plan.error());
      if (settings.technique == Technique::Translucent && !plan->indirect_light && !plan->surface_shading)
        warn("translucent: the transfer function has no indirect light (transport colours or a blur angle) and no "
             "surface weight, so the image equals half-angle's (see --explain)");
      if (o.explain) print_plan(std::cout, *plan);
      if (o.explain_only) return kExitOk;
    }
    where = engine->device().name;
    render_frame = [&](int k) -> Result<Image> {
      RenderStats stats;
      Image image;
      if (bricks) {
        VKVOL_ASSIGN(image, render_bricked(*engine, volume, *bricks, tf, camera_of(k), lights_of(k), settings, &stats));
        if (verbose)
          std::cerr << "vkvol: bricks rendered in turn, at most " << bytes_text(stats.device_bytes)
                    << " of device memory allocated at once\n";
      } else if (frames == 1 && !o.quiet) {
        // One frame: rendered in chunks so a long one shows its progress (an orbit reports frames).
        Progress chunks("render", 1.0, {.delay_seconds = o.progress_now ? 0.0 : 0.5});
        AsyncRenderOptions async;
        async.on_progress = [&](double done) { chunks.update(done); };
        VKVOL_ASSIGN(RenderTask task, engine->render_async(tf, camera_of(k), lights_of(k), settings, async));
        VKVOL_ASSIGN(image, task.wait());
        stats = task.stats();
      } else {
        VKVOL_ASSIGN(image, engine->render(tf, camera_of(k), lights_of(k), settings, &stats));
      }
      gpu_ms += stats.gpu_ms;
      if (o.explain && k == 0)
        std::cout << "  measured: gpu " << stats.gpu_ms << " ms, host " << stats.host_ms << " ms, device memory "
                  << bytes_text(stats.device_bytes) << " (" << stats.device_bytes << " B) allocated\n";
      // Checked before the frame's files are written, so a validation message leaves none.
      const std::uint64_t count = std::max<std::uint64_t>(messages.load(), engine->validation_message_count());
      if (o.validate && count > 0)
        return make_error(ErrorCode::Internal, std::to_string(count) + " validation message(s); no image written");
      return image;
    };
  }

  // All or nothing: every file (of every frame) is written before any replaces what was there.
  const ExrPixelType exr_type = scene.exr_float ? ExrPixelType::Float : ExrPixelType::Half;
  const auto say_rendered = [&] {
    if (!verbose) return;
    std::cerr << "vkvol: rendered " << (frames > 1 ? std::to_string(frames) + " frames of " : "") << settings.width
              << "x" << settings.height << ", ";
    if (settings.supersample > 1)
      std::cerr << settings.supersample << "x" << settings.supersample << " samples per pixel, ";
    if (o.path_trace > 0) {
      std::cerr << o.path_trace << " paths per pixel"
                << (o.path_depth > 0 ? " of at most " + std::to_string(o.path_depth) + " scattering events" : "")
                << " (estimated noise " << format_number(std::round(path_noise * 1e4) / 100.0) << " % relative RMSE)";
    } else if (o.reference) {
      std::cerr << "step " << (o.reference_step > 0.0 ? std::to_string(o.reference_step) : "default");
    } else if (settings.sample_distance_world > 0.0) {
      std::cerr << "sample distance " << settings.sample_distance_world;
    } else {
      std::cerr << settings.slices << " slices";
    }
    std::cerr << ", " << (o.path_trace > 0 ? "multiple scattering" : o.reference ? "reference" : to_string(settings.technique))
              << " on " << where << " in "
              << static_cast<long>(render_time.ms()) << " ms";
    if (frames > 1) {
      std::cerr << " with writing (" << static_cast<long>(render_time.ms() / frames) << " ms a frame";
      if (!o.reference && o.path_trace == 0) std::cerr << ", GPU " << static_cast<long>(gpu_ms / frames) << " ms";
      std::cerr << ")";
    }
    std::cerr << "\n";
  };
  if (frames == 1) {
    auto image = render_frame(0);
    if (!image.ok()) return fail(image.error());
    say_rendered();
    if (auto r = write_images(frame_outputs.front(), *image, exr_type); !r.ok()) return fail(r.error());
  } else {
    // Each frame is rendered as its files come due, so one frame is in memory at a time.
    Progress orbit_progress("orbit", double(frames), {.quiet = o.quiet, .delay_seconds = o.progress_now ? 0.0 : 0.5});
    auto written = write_image_sequence(
        frame_outputs,
        [&](int k) -> Result<Image> {
          VKVOL_ASSIGN(Image image, render_frame(k));
          orbit_progress.update(double(k + 1), "frame " + std::to_string(k + 1) + " of " + std::to_string(frames));
          return image;
        },
        exr_type);
    orbit_progress.finish();
    if (!written.ok()) return fail(written.error());
    say_rendered();
  }
  if (verbose) {
    if (frames > 1) {
      std::cerr << "vkvol: wrote " << frames << " frames: " << frame_outputs.front().front() << " .. "
                << frame_outputs.back().front() << "\n";
    } else {
      for (const std::string& out : frame_outputs.front()) std::cerr << "vkvol: wrote " << out << "\n";
    }
    std::cerr << "vkvol: done in " << static_cast<long>(total.ms()) << " ms\n";
  }
  return kExitOk;
}

// X0,X1,Y0,Y1,Z0,Z1 with each min below its max.
Result<CropBox> crop_box(std::string_view flag, std::string_view v) {
  VKVOL_ASSIGN(const std::vector<double> n, value::numbers(flag, v, 6));
  CropBox box{{n[0], n[2], n[4]}, {n[1], n[3], n[5]}};
  for (int a = 0; a < 3; ++a)
    if (!(box.min[a] < box.max[a]))
      return value::usage(std::string(flag) + ": each range must run from low to high, got " + format_number(box.min[a]) +
                          " .. " + format_number(box.max[a]) + " on " + "xyz"[a]);
  return box;
}

Result<void> set_technique(RenderOptions& o, std::string_view v) {
  auto t = parse_technique(v);
  if (!t.ok()) return value::usage("--technique: " + t.error().message);
  o.technique = *t;
  return {};
}

}  // namespace

Command render_command(RenderOptions& o) {
  const Scene s;
  const RenderSettings& r = s.render;
  const auto light_flag = [&o](const char* name) { o.light_flags_given.emplace_back(name); };
  Command c;
  c.name = "render";
  c.usage = "vkvol render [SCENE.json|VOLUME] [options] -o OUT.png|OUT.exr";
  c.summary = "Renders a volume. The argument is a scene file (.json) or a volume (by its extension, a DICOM "
              "directory or demo:NAME); flags override the scene, and without one the defaults below apply.";
  c.groups.push_back(
      {"",
       {
           {"-o", "FILE", "output image, .png (8-bit sRGB) or .exr (linear, premultiplied); repeatable, all written or none",
            "the scene's \"output\"; required without one",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(std::string path, value::nonempty("-o", v));
              o.outputs.push_back(std::move(path));
              return {};
            }},
           flag::text("--volume", "FILE|demo:NAME", "volume file or built-in volume (" + demo_list() + ")", s.volume,
                      o.volume),
           {"--technique", "NAME", technique_list(), to_string(r.technique),
            [&o](std::string_view v) { return set_technique(o, v); }},
           {"--slices", "N", "slices across the volume's depth, 1 to " + std::to_string(RenderSettings::kMaxSlices),
            std::to_string(r.slices),
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--slices", v, 1, RenderSettings::kMaxSlices));
              o.slices = int(n);
              return {};
            }},
           {"--supersample", "N",
            "render N x N pixels per output pixel and average them (box filter), 1 to " +
                std::to_string(RenderSettings::kMaxSupersample) + ": thin, sharp structures alias less",
            std::to_string(r.supersample),
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--supersample", v, 1, RenderSettings::kMaxSupersample));
              o.supersample = int(n);
              return {};
            }},
           {"--sample-distance", "D", "world distance between slices; > 0 overrides --slices", "0",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const double d, value::number("--sample-distance", v));
              if (d < 0.0) return value::usage("--sample-distance: must be >= 0");
              o.sample_distance = d;
              return {};
            }},
           {"--error", "E",
            "choose slices, precision and light buffer so the relative RMSE against the converged reference stays "
            "under E (e.g. 0.01), from calibration renders; excludes --slices, --sample-distance, --precision",
            "off",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const double e, value::number("--error", v));
              if (!(e > 0.0 && e < 1.0))
                return value::usage("--error: a relative RMSE in (0, 1) such as 0.01, got '" + std::string(v) + "'");
              o.error_target = e;
              return {};
            }},
           flag::size("--size", "image size", format_size({r.width, r.height}), o.size),
           {"--background", "R,G,B,A|transparent", "straight RGBA under the volume", format_vec(r.background),
            [&o](std::string_view v) -> Result<void> {
              if (v == "transparent") {
                o.background = glm::dvec4(0.0);
                return {};
              }
              VKVOL_ASSIGN(const std::vector<double> b, value::numbers("--background", v, 4));
              for (double x : b)
                if (!(x >= 0.0 && x <= kMaxRadiance))
                  return value::usage("--background: colour must be in [0, 1e30] and alpha in [0, 1], got '" + std::string(v) + "'");
              if (b[3] > 1.0) return value::usage("--background: alpha must be in [0, 1], got '" + std::string(v) + "'");
              o.background = glm::dvec4(b[0], b[1], b[2], b[3]);
              return {};
            }},
           flag::precision("eye (and light) buffer format", to_string(r.precision), o.precision),
           {"--preintegration", "off|on|auto",
            "pre-integrated classification (view-aligned, half-angle): each slab classified from the transfer "
            "function integrated between its front and back samples; auto: where the plan finds it pays",
            to_string(r.preintegration),
            [&o](std::string_view v) -> Result<void> {
              auto p = parse_preintegration(v);
              if (!p.ok()) return value::usage("--preintegration: " + p.error().message);
              o.preintegration = *p;
              return {};
            }},
           flag::on("--exr-float", "write 32-bit float EXR pixels", o.exr_float, "off (half)"),
           {"--termination-opacity", "A",
            "front-to-back eye passes stop a pixel once its alpha reaches A, in (0, 1]; 1 turns early ray "
            "termination off",
            format_number(r.termination_opacity),
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const double a, value::number("--termination-opacity", v));
              if (!(a > 0.0 && a <= 1.0))
                return value::usage("--termination-opacity: must be in (0, 1], got '" + std::string(v) + "'");
              o.termination_opacity = a;
              return {};
            }},
       }});
  c.groups.push_back(transfer_flag_group(o.transfer));
  c.groups.push_back(
      {"Camera",
       {
           {"--view", "NAME",
            "look at one side: anterior, posterior, left, right, superior, inferior (of an oriented volume: "
            "NIfTI, NRRD, MetaImage, DICOM), or +x, -x, +y, -y, +z, -z (seen from that side)",
            "anterior for an oriented volume, else --camera-dir's default",
            [&o](std::string_view v) -> Result<void> {
              auto view = parse_view(v);
              if (!view.ok()) return value::usage("--view: " + view.error().message);
              o.view = *view;
              return {};
            }},
           {"--camera-dir", "X,Y,Z", "view direction; the camera is fitted to the volume",
            format_vec(CameraSpec::default_direction()),
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(o.camera_dir, value::direction("--camera-dir", v));
              return {};
            }},
           {"--camera-pos", "X,Y,Z", "explicit eye position", "none (fitted)",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(o.camera_pos, value::vec3("--camera-pos", v));
              return {};
            }},
           {"--camera-target", "X,Y,Z", "point looked at", "the volume's centre",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(o.camera_target, value::vec3("--camera-target", v));
              return {};
            }},
           {"--camera-up", "X,Y,Z", "up direction", "superior for an oriented volume, +z for --view +x..-y, else +y",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(o.camera_up, value::direction("--camera-up", v));
              return {};
            }},
           {"--fov", "DEG", "vertical field of view, in (0, 180)", format_number(s.camera.fov_y_deg),
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const double f, value::number("--fov", v));
              if (!(f > 0.0 && f < 180.0)) return value::usage("--fov: must be in (0, 180) degrees, got '" + std::string(v) + "'");
              o.fov_deg = f;
              return {};
            }},
           flag::on("--ortho", "orthographic projection", o.ortho, "off (perspective)"),
           {"--ortho-height", "H", "orthographic: the view's height in world units", "fitted to the volume",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const double h, value::number("--ortho-height", v));
              if (!(h > 0.0)) return value::usage("--ortho-height: must be > 0, got '" + std::string(v) + "'");
              o.ortho_height = h;
              return {};
            }},
           {"--orbit", "N",
            "a turntable: N frames, the camera turning about its target by --orbit-degrees in all (the volume loaded "
            "and uploaded once); each -o names frame k with %d or %03d, e.g. frames/f_%03d.png",
            "off (one frame)",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--orbit", v, 1, 3600));
              o.orbit = int(n);
              return {};
            }},
           {"--orbit-axis", "up|x|y|z", "what the orbit turns about: the camera's up, or a world axis", "up",
            [&o](std::string_view v) -> Result<void> {
              if (v != "up" && v != "x" && v != "y" && v != "z")
                return value::usage("--orbit-axis: expected up, x, y or z, got '" + std::string(v) + "'");
              o.orbit_axis = std::string(v);
              return {};
            }},
           flag::on("--orbit-fixed-lights", "world-space lights stay where they are as the camera orbits",
                    o.orbit_fixed_lights, "off (they turn with the camera, as on a turntable)"),
           {"--orbit-degrees", "DEG", "the whole orbit's turn (360: frame N would repeat frame 0)", "360",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const double d, value::number("--orbit-degrees", v));
              if (!(std::abs(d) > 0.0 && std::abs(d) <= 36000.0))
                return value::usage("--orbit-degrees: must be non-zero and at most 36000 in size, got '" +
                                    std::string(v) + "'");
              o.orbit_degrees = d;
              return {};
            }},
       }});
  c.groups.push_back(
      {"Clipping (what lies outside neither shows nor casts shadows)",
       {
           {"--crop", "X0,X1,Y0,Y1,Z0,Z1", "keep only this box, in world units", "the scene's, else none",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(o.crop, crop_box("--crop", v));
              o.crop_voxels.reset();
              return {};
            }},
           {"--crop-voxels", "I0,I1,J0,J1,K0,K1", "keep only this box, in voxel indices (inclusive)",
            "the scene's, else none",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(o.crop_voxels, crop_box("--crop-voxels", v));
              o.crop.reset();
              return {};
            }},
           {"--clip", "NX,NY,NZ,D",
            "keep the half-space NX*x + NY*y + NZ*z + D >= 0 (world units); repeatable, up to " +
                std::to_string(RenderSettings::kMaxClipPlanes),
            "the scene's, else none",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::vector<double> p, value::numbers("--clip", v, 4));
              if (!(glm::length(glm::dvec3(p[0], p[1], p[2])) > 0.0))
                return value::usage("--clip: the normal NX,NY,NZ must not be zero");
              if (o.clip_planes.size() >= std::size_t(RenderSettings::kMaxClipPlanes))
                return value::usage("--clip: at most " + std::to_string(RenderSettings::kMaxClipPlanes) + " planes");
              o.clip_planes.push_back({{p[0], p[1], p[2]}, p[3]});
              return {};
            }},
       }});
  c.groups.push_back(
      {"Lighting (half-angle and translucent)",
       {
           {"--light-dir", "X,Y,Z", "a directional light travelling along this world direction",
            "the scene's light, else a key light from the viewer's upper left (see --light-camera-dir)",
            [&o, light_flag](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(o.light_dir, value::direction("--light-dir", v));
              light_flag("--light-dir");
              return {};
            }},
           {"--light-camera-dir", "X,Y,Z",
            "a directional light fixed to the camera, travelling along this direction of the camera's frame (x "
            "right, y up, z towards the viewer), so it turns with the view",
            format_vec(camera_key_light().direction),
            [&o, light_flag](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(o.light_camera_dir, value::direction("--light-camera-dir", v));
              light_flag("--light-camera-dir");
              return {};
            }},
           {"--light-pos", "X,Y,Z", "a point light at this world position", "none",
            [&o, light_flag](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(o.light_pos, value::vec3("--light-pos", v));
              light_flag("--light-pos");
              return {};
            }},
           {"--light-color", "R,G,B", "linear light colour, each in [0, 1e30]", "1,1,1",
            [&o, light_flag](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const glm::dvec3 col, value::vec3("--light-color", v));
              for (int i = 0; i < 3; ++i)
                if (!(col[i] >= 0.0 && col[i] <= kMaxRadiance))
                  return value::usage("--light-color: components must be in [0, 1e30]");
              o.light_color = col;
              light_flag("--light-color");
              return {};
            }},
           {"--light-intensity", "I",
            "irradiance of a directional light (intensity per steradian of a point light), in [0, 1e30]",
            "the scene's, else 4π",
            [&o, light_flag](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const double i, value::number("--light-intensity", v));
              if (!(i >= 0.0 && i <= kMaxRadiance)) return value::usage("--light-intensity: must be in [0, 1e30]");
              o.light_intensity = i;
              light_flag("--light-intensity");
              return {};
            }},
           {"--light-buffer", "WxH", "light buffer size",
            "the image size, raised towards a texel per voxel seen from the light, to at most twice its side",
            [&o, light_flag](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(o.light_buffer, value::size("--light-buffer", v, RenderSettings::kMaxImageSize));
              light_flag("--light-buffer");
              return {};
            }},
           {"--phase-g", "G", "Henyey-Greenstein asymmetry in (-1, 1); 0 is isotropic", format_number(r.phase_g),
            [&o, light_flag](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const double g, value::number("--phase-g", v));
              if (!(g > -1.0 && g < 1.0)) return value::usage("--phase-g: must be in (-1, 1), got '" + std::string(v) + "'");
              o.phase_g = g;
              light_flag("--phase-g");
              return {};
            }},
       }});
  c.groups.push_back(
      {"Device, reference and output",
       {
           flag::device(o.device),
           flag::on("--validate", "Khronos validation; any message fails the run", o.validate),
           {"--bricks", "X,Y,Z",
            "split the volume into X*Y*Z bricks, rendered one after another and composited in visibility order "
            "(view-aligned, half-angle and translucent; docs/DISTRIBUTED.md); with --distributed, one brick per MPI "
            "rank",
            "one brick, or as many as --texture-limit needs (with --distributed: the rank count, factored)",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::vector<std::int64_t> n, value::integers("--bricks", v, 3, 1, 4096));
              o.bricks = glm::ivec3(int(n[0]), int(n[1]), int(n[2]));
              return {};
            }},
           {"--texture-limit", "N",
            "no brick larger than N voxels along an axis: a volume over it is split into bricks (as --bricks)",
            "the device's 3D image limit",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--texture-limit", v, 8, 1 << 20));
              o.texture_limit = int(n);
              return {};
            }},
           flag::on("--distributed",
                    "render on the ranks of an MPI job, one brick each: mpirun -np N vkvol render --distributed ...; "
                    "rank 0 writes the output",
                    o.distributed),
           flag::on("--reference", "render with the CPU reference instead of the GPU (no Vulkan needed)", o.reference),
           flag::reference_step("reference ray-march step, world units", "0 (a quarter voxel)", o.reference_step),
           flag::reference_light_rays(o.reference_light_rays),
           {"--path-trace", "SPP",
            "render multiple scattering of the lit medium (every order, the truth translucency approximates) with "
            "the CPU path tracer, SPP paths per pixel; prints its estimated noise (needs one light and no surface "
            "shading)",
            "off",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--path-trace", v, 2, 1 << 20));
              o.path_trace = int(n);
              return {};
            }},
           {"--path-depth", "N", "with --path-trace: at most N scattering events per path (1: single scattering)",
            "0 (unlimited)",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--path-depth", v, 1, 1 << 20));
              o.path_depth = int(n);
              return {};
            }},
           flag::on("--quiet", "no progress lines on stderr (warnings and errors still print)", o.quiet),
           flag::on("--progress", "report the progress of a render, a reference render or an orbit from the start (by "
                    "default it shows once the work has run half a second)", o.progress_now),
           flag::on("--explain",
                    "print the render plan (passes, terms and why, buffers, device memory) to stdout, then render",
                    o.explain),
           {"--explain-only", "", "print the render plan and render nothing (no -o needed)", "off",
            [&o](std::string_view) -> Result<void> {
              o.explain = o.explain_only = true;
              return {};
            }},
           flag::on("--no-prune", "keep every term of the technique (the full model)", o.no_prune),
       }});
  c.groups.push_back(volume_flag_group(o.volume_flags));
  return c;
}

int run_render(std::span<const std::string> args) {
  RenderOptions o;
  const Command command = render_command(o);
  std::vector<std::string> operands;
  if (const auto done = parse_or_exit(command, args, operands)) return *done;
  if (!operands.empty()) o.input = operands.front();
  if (o.view && o.camera_dir) return fail("--view and --camera-dir both say where to look: give one", kExitUsage);
  if (o.light_dir && o.light_camera_dir)
    return fail("--light-dir (world) and --light-camera-dir (camera) both give the light's direction: give one",
                kExitUsage);
  // --error chooses the slice count and the precision itself.
  if (o.error_target && (o.slices || o.sample_distance || o.precision))
    return fail("--error chooses slices and precision: it excludes --slices, --sample-distance and --precision",
                kExitUsage);
  if (o.error_target && o.reference) return fail("--error needs the GPU renderer, not --reference", kExitUsage);
  if (o.path_trace && (o.reference || o.error_target))
    return fail("--path-trace is a renderer of its own: it excludes --reference and --error", kExitUsage);
  if (o.path_depth && !o.path_trace) return fail("--path-depth needs --path-trace", kExitUsage);
  const bool bricked = o.bricks || o.texture_limit || o.distributed;
  if (bricked && (o.reference || o.path_trace || o.error_target || o.orbit || o.explain))
    return fail("--bricks, --texture-limit and --distributed render on the GPU, one frame: they exclude --reference, "
                "--path-trace, --error, --orbit and --explain",
                kExitUsage);
  if (o.distributed) return render_distributed_job(o);
  return render(o);
}

}  // namespace vkvol::cli
