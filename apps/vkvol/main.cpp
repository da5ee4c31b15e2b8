// vkvol: the command-line front end. Parses into CliOptions, drives the engine, and turns every
// failure into one line on stderr and an exit status: 0 success, 1 runtime failure, 2 usage error.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "cli_options.h"
#include "bench.h"
#include "switching_report.h"
#include "vkvol/engine.h"
#include "vkvol/error_target.h"
#include "vkvol/image.h"
#include "vkvol/reference.h"
#include "vkvol/scene.h"
#include "vkvol/version.h"
#include "vkvol/volume_io.h"

namespace vkvol::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

// A failed step: the message for stderr and which exit status it means.
struct Failure {
  int exit_code = kExitFailure;
  std::string message;
};

int report(const Failure& failure) {
  std::string line = failure.message;
  std::replace(line.begin(), line.end(), '\n', ' ');  // the error is always exactly one line
  std::cerr << "vkvol: error: " << line << std::endl;
  return failure.exit_code;
}

int report(const Error& error, int exit_code = kExitFailure) { return report(Failure{exit_code, error.message}); }

class Stopwatch {
 public:
  double ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::string bytes_text(std::uint64_t bytes) {
  std::ostringstream ss;
  ss.precision(1);
  ss << std::fixed;
  if (bytes >= (1ull << 30)) {
    ss << static_cast<double>(bytes) / static_cast<double>(1ull << 30) << " GiB";
  } else if (bytes >= (1ull << 20)) {
    ss << static_cast<double>(bytes) / static_cast<double>(1ull << 20) << " MiB";
  } else if (bytes >= (1ull << 10)) {
    ss << static_cast<double>(bytes) / 1024.0 << " KiB";
  } else {
    ss << bytes << " B";
  }
  return ss.str();
}

std::string vec_text(glm::dvec3 v) {
  std::ostringstream ss;
  ss << v.x << ", " << v.y << ", " << v.z;
  return ss.str();
}

// `--explain`: the render plan, one fact a line.
void print_plan(std::ostream& out, const RenderPlan& plan) {
  out << "plan: " << to_string(plan.requested);
  if (plan.technique != plan.requested) out << " (runs as " << to_string(plan.technique) << ")";
  out << ", pruning " << (plan.pruned ? "on" : "off") << "\n";
  out << "  passes per slice: " << plan.eye_passes_per_slice << " eye, " << plan.light_passes_per_slice << " light\n";
  out << "  slices: " << plan.slices << " planned, " << plan.slices_drawn << " drawn after skipping (tight box "
      << static_cast<long>(plan.drawn_box_fraction * 1000.0 + 0.5) / 10.0 << "% of the volume)\n";
  out << "  draws: " << plan.eye_draws << " eye, " << plan.light_draws << " light\n";
  for (const PlanTerm& t : plan.terms)
    out << "  term " << t.name << ": " << (t.on ? "on" : "off") << " (" << t.reason << ")\n";
  for (const PlanBuffer& b : plan.buffers) {
    out << "  buffer " << b.name << ": " << (b.count > 1 ? std::to_string(b.count) + " x " : "") << b.format << " "
        << b.width;
    if (b.height > 1 || b.depth > 1) out << "x" << b.height;
    if (b.depth > 1) out << "x" << b.depth;
    out << ", " << bytes_text(b.bytes) << " (" << b.bytes << " B)\n";
  }
  out << "  device memory: " << bytes_text(plan.device_bytes) << " (" << plan.device_bytes << " B)\n";
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Everything about the output path that can fail is checked before the slow work starts.
Result<void> check_output_path(const std::string& path) {
  const fs::path p(path);
  const std::string ext = lower(p.extension().string());
  if (ext != ".png" && ext != ".exr") {
    return make_error(ErrorCode::InvalidArgument,
                      "output '" + path + "': unsupported extension (expected .png or .exr)");
  }
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) {
    return make_error(ErrorCode::Io, "output '" + path + "': directory '" + dir.string() + "' does not exist");
  }
  if (!fs::is_directory(st)) {
    return make_error(ErrorCode::Io, "output '" + path + "': '" + dir.string() + "' is not a directory");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    return make_error(ErrorCode::Io, "output '" + path + "': directory '" + dir.string() + "' is not writable");
  }
  if (fs::is_directory(fs::status(p, ec))) {
    return make_error(ErrorCode::Io, "output '" + path + "' is a directory");
  }
  return {};
}

void apply_volume_flags(const CliOptions& o, LoadOptions& load) {
  if (o.raw_dims) load.raw.dims = *o.raw_dims;
  if (o.raw_type) load.raw.type = *o.raw_type;
  if (o.raw_spacing) load.raw.spacing = *o.raw_spacing;
  if (o.raw_origin) load.raw.origin = *o.raw_origin;
  if (o.raw_big_endian) load.raw.big_endian = true;
  if (o.raw_header_bytes) load.raw.header_bytes = *o.raw_header_bytes;
  if (o.component) load.component = *o.component;
}

// The light a lit technique gets when the scene names none: white, from above and slightly
// behind the left shoulder of a default camera, with irradiance 4π so that unshadowed isotropic
// single scattering (phase 1/4π) returns the reflective colour.
Light default_light() {
  Light light;
  light.direction = glm::normalize(glm::dvec3(0.4, -1.0, -0.3));
  light.intensity = 4.0 * 3.14159265358979323846;
  return light;
}

// Flags override the scene; a flag that changes how the camera is placed drops the scene's
// explicit look-at so the two never mix.
void apply_render_flags(const CliOptions& o, Scene& scene) {
  if (o.volume) scene.volume = *o.volume;
  apply_volume_flags(o, scene.load);
  if (o.technique) scene.render.technique = *o.technique;
  if (o.slices) scene.render.slices = *o.slices;
  if (o.sample_distance) scene.render.sample_distance_world = *o.sample_distance;
  if (o.size) {
    scene.render.width = o.size->x;
    scene.render.height = o.size->y;
  }
  if (o.background) scene.render.background = *o.background;
  if (o.precision) scene.render.precision = *o.precision;
  if (o.exr_float) scene.exr_float = true;
  CameraSpec& cam = scene.camera;
  if (o.camera_dir) {
    cam.direction = *o.camera_dir;
    if (!o.camera_pos) cam.position.reset();
    if (!o.camera_target) cam.target.reset();
  }
  if (o.camera_pos) cam.position = *o.camera_pos;
  if (o.camera_target) cam.target = *o.camera_target;
  if (o.camera_up) cam.up = *o.camera_up;
  if (o.fov_deg) cam.fov_y_deg = *o.fov_deg;
  if (o.ortho) cam.projection = Projection::Orthographic;
  if (o.light_buffer) {
    scene.render.light_buffer_width = o.light_buffer->x;
    scene.render.light_buffer_height = o.light_buffer->y;
  }
  if (o.phase_g) scene.render.phase_g = *o.phase_g;
  if (o.termination_opacity) scene.render.termination_opacity = *o.termination_opacity;
  if (o.light_dir || o.light_pos || o.light_color || o.light_intensity) {
    Light light = scene.lights.empty() ? default_light() : scene.lights.front();
    if (o.light_dir) {
      light.type = LightType::Directional;
      light.direction = *o.light_dir;
    }
    if (o.light_pos) {
      light.type = LightType::Point;
      light.position = *o.light_pos;
    }
    if (o.light_color) light.color = *o.light_color;
    if (o.light_intensity) light.intensity = *o.light_intensity;
    scene.lights.assign(1, light);
  }
  const bool lit = scene.render.technique == Technique::HalfAngle || scene.render.technique == Technique::Translucent;
  if (lit && scene.lights.empty()) scene.lights.push_back(default_light());
}

int run_render(const CliOptions& o) {
  if (o.help) {
    std::cout << render_help_text();
    return kExitOk;
  }
  const bool verbose = !o.quiet;
  const Stopwatch total;

  Scene scene;
  if (!o.scene_path.empty()) {
    auto loaded = load_scene_file(o.scene_path);
    if (!loaded.ok()) return report(loaded.error());
    scene = std::move(loaded).value();
  }
  apply_render_flags(o, scene);
  if (o.tf_path) {
    auto tf = TransferFunction::load(*o.tf_path);
    if (!tf.ok()) return report(tf.error());
    scene.transfer_function = std::move(tf).value();
  }
  const std::vector<std::string> outputs =
      o.outputs.empty() ? (scene.output.empty() ? std::vector<std::string>{} : std::vector<std::string>{scene.output})
                        : o.outputs;
  if (o.explain && o.reference) return report(Failure{kExitUsage, "--explain needs the GPU renderer, not --reference"});
  if (outputs.empty() && !o.explain_only) {
    return report(Failure{kExitUsage, "no output file: pass -o OUT.png|OUT.exr (or \"output\" in the scene)"});
  }
  if (auto r = scene.render.validate(); !r.ok()) return report(r.error());
  if (o.camera_pos && o.camera_target && *o.camera_pos == *o.camera_target) {
    return report(Failure{kExitUsage, "--camera-pos and --camera-target must differ"});
  }
  for (const std::string& output : outputs) {
    if (auto r = check_output_path(output); !r.ok()) {
      // A bad -o is a usage error; a bad "output" in the scene file is the file's problem.
      const bool from_flag = !o.outputs.empty();
      return report(r.error(), from_flag && r.error().code == ErrorCode::InvalidArgument ? kExitUsage : kExitFailure);
    }
  }

  const Stopwatch load_time;
  auto loaded = load_volume(scene.volume, scene.load);
  if (!loaded.ok()) return report(loaded.error());
  const Volume volume = std::move(loaded).value();
  if (verbose) {
    const glm::ivec3 d = volume.dims();
    std::cerr << "vkvol: loaded " << scene.volume << ": " << d.x << "x" << d.y << "x" << d.z << " "
              << to_string(volume.type()) << " in " << static_cast<long>(load_time.ms()) << " ms\n";
  }

  TransferFunction tf;
  if (scene.transfer_function) {
    tf = *scene.transfer_function;
  } else {
    const glm::dvec3 sp = volume.spacing();
    tf = TransferFunction::default_for(volume.value_min(), volume.value_max(), std::min({sp.x, sp.y, sp.z}));
  }
  if (auto r = tf.validate(); !r.ok()) return report(r.error());

  RenderSettings& settings = scene.render;  // --error replaces slices, precision and light buffer
  const double aspect = static_cast<double>(settings.width) / settings.height;
  const Camera camera = scene.camera.resolve(volume.bounds(), aspect);

  Image image;
  const Stopwatch render_time;
  std::string where;
  if (o.reference) {
    ReferenceOptions ref;
    ref.step_world = o.reference_step;
    auto rendered = render_reference(volume, tf, camera, scene.lights, settings, ref);
    if (!rendered.ok()) return report(rendered.error());
    image = std::move(rendered).value();
    where = "the CPU";
  } else {
    std::atomic<std::uint64_t> messages{0};
    std::mutex print_mutex;
    EngineOptions engine_options;
    engine_options.device = o.device;
    engine_options.validate = o.validate;
    engine_options.on_validation_message = [&](const std::string& message) {
      ++messages;
      const std::lock_guard<std::mutex> lock(print_mutex);
      std::cerr << "vkvol: validation: " << message << "\n";
    };
    auto engine = Engine::create(engine_options);
    if (!engine.ok()) return report(engine.error());
    if (auto r = engine->set_volume(volume); !r.ok()) return report(r.error());
    EngineTuning tuning;
    tuning.prune = !o.no_prune;
    engine->set_tuning(tuning);
    if (o.error_target) {
      // Calibration progress only once it has taken long enough to be worth a line.
      const Stopwatch calibration;
      ErrorTargetOptions eto;
      if (verbose)
        eto.on_progress = [&](const std::string& what) {
          if (calibration.ms() > 1000.0) std::cerr << "vkvol: " << what << "\n";
        };
      auto choice = choose_for_error(*engine, volume, tf, camera, scene.lights, settings, *o.error_target, eto);
      if (!choice.ok()) return report(choice.error());
      settings = choice->settings;
      // Not reachable is not a failure: the best settings found still render, with a warning.
      if (!choice->reachable) std::cerr << "vkvol: warning: --error: " << choice->warning << "\n";
      if (verbose) std::cerr << "vkvol: --error " << *o.error_target << ": " << describe(*choice) << "\n";
      if (o.explain) std::cout << "error target: " << describe(*choice) << "\n";
    }
    if (o.explain) {
      auto plan = engine->plan(tf, camera, scene.lights, settings);
      if (!plan.ok()) return report(plan.error());
      print_plan(std::cout, *plan);
      if (o.explain_only) return kExitOk;
    }
    RenderStats stats;
    auto rendered = engine->render(tf, camera, scene.lights, settings, &stats);
    if (!rendered.ok()) return report(rendered.error());
    image = std::move(rendered).value();
    where = engine->device().name;
    if (o.explain)
      std::cout << "  measured: gpu " << stats.gpu_ms << " ms, host " << stats.host_ms << " ms, device memory "
                << bytes_text(stats.device_bytes) << " (" << stats.device_bytes << " B) allocated\n";
    const std::uint64_t count = std::max<std::uint64_t>(messages.load(), engine->validation_message_count());
    if (o.validate && count > 0) {
      return report(Failure{kExitFailure, std::to_string(count) + " validation message(s); no image written"});
    }
  }
  if (verbose) {
    std::cerr << "vkvol: rendered " << settings.width << "x" << settings.height << ", ";
    if (o.reference) {
      std::cerr << "step " << (o.reference_step > 0.0 ? std::to_string(o.reference_step) : "default");
    } else if (settings.sample_distance_world > 0.0) {
      std::cerr << "sample distance " << settings.sample_distance_world;
    } else {
      std::cerr << settings.slices << " slices";
    }
    std::cerr << ", " << (o.reference ? "reference" : to_string(settings.technique)) << " on " << where << " in "
              << static_cast<long>(render_time.ms()) << " ms\n";
  }

  const ExrPixelType exr_type = scene.exr_float ? ExrPixelType::Float : ExrPixelType::Half;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (auto r = write_image(outputs[i], image, exr_type); !r.ok()) {
      // All or nothing: take back the outputs this run already wrote.
      for (std::size_t j = 0; j < i; ++j) std::filesystem::remove(outputs[j]);
      return report(r.error());
    }
    if (verbose) std::cerr << "vkvol: wrote " << outputs[i] << "\n";
  }
  if (verbose) std::cerr << "vkvol: done in " << static_cast<long>(total.ms()) << " ms\n";
  return kExitOk;
}

int run_list_devices() {
  auto devices = Engine::list_devices();
  if (!devices.ok()) return report(devices.error());
  if (devices->empty()) {
    std::cout << "no Vulkan devices found\n";
    return kExitOk;
  }
  // Columns as wide as their longest entry.
  std::vector<std::vector<std::string>> rows = {{"index", "name", "type", "api", "driver", "memory", "max 3D"}};
  for (const DeviceInfo& d : *devices) {
    rows.push_back({std::to_string(d.index), d.name, d.type, d.api_version, d.driver,
                    bytes_text(d.device_local_bytes), std::to_string(d.max_image_dimension_3d)});
  }
  std::vector<std::size_t> width(rows[0].size(), 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += row[c] + std::string(width[c] - row[c].size(), ' ') + (c + 1 < row.size() ? "  " : "");
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    std::cout << line << "\n";
  }
  return kExitOk;
}

int run_info(const CliOptions& o) {
  if (o.help) {
    std::cout << info_help_text();
    return kExitOk;
  }
  if (o.list_devices) return run_list_devices();
  LoadOptions load;
  apply_volume_flags(o, load);
  auto loaded = load_volume(o.info_source, load);
  if (!loaded.ok()) return report(loaded.error());
  const Volume& v = *loaded;
  const glm::ivec3 d = v.dims();
  const Box box = v.bounds();
  // The engine uploads the voxels as a 3D texture of their own type, so it needs what the host holds.
  const std::uint64_t texture_bytes = static_cast<std::uint64_t>(v.voxel_count()) * voxel_size_bytes(v.type());
  std::cout << "source:       " << o.info_source << "\n";
  if (!v.description.empty()) std::cout << "description:  " << v.description << "\n";
  std::cout << "dims:         " << d.x << "x" << d.y << "x" << d.z << "\n"
            << "type:         " << to_string(v.type()) << "\n"
            << "spacing:      " << vec_text(v.spacing()) << "\n"
            << "origin:       " << vec_text(v.origin()) << "\n"
            << "box:          [" << vec_text(box.min) << "] .. [" << vec_text(box.max) << "]\n"
            << "value range:  " << v.value_min() << " .. " << v.value_max() << "\n"
            << "host bytes:   " << v.size_bytes() << " (" << bytes_text(v.size_bytes()) << ")\n"
            << "GPU texture:  " << texture_bytes << " (" << bytes_text(texture_bytes) << ")\n"
            // One 2D array per axis, each holding every voxel once; built on first axis-aligned render.
            << "axis-aligned stacks: " << 3 * texture_bytes << " bytes (" << bytes_text(3 * texture_bytes) << ")\n";
  return kExitOk;
}

int run(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  auto parsed = parse_command_line(args);
  if (!parsed.ok()) return report(parsed.error(), kExitUsage);
  const CliOptions& o = *parsed;
  switch (o.command) {
    case Command::None:
      std::cerr << help_text();
      return kExitUsage;
    case Command::Help:
      std::cout << help_text();
      return kExitOk;
    case Command::Version:
      std::cout << "vkvol " << version_string() << "\n";
      return kExitOk;
    case Command::Render: return run_render(o);
    case Command::Info: return run_info(o);
    case Command::SwitchingReport: return run_switching_report(o.command_args);
    case Command::Bench: return run_bench(o.command_args);
  }
  return kExitUsage;
}

}  // namespace
}  // namespace vkvol::cli

int main(int argc, char** argv) {
  // Over a file-size limit the kernel's default is to kill the process, leaving a partial
  // temporary file; ignored, the write fails with EFBIG and the writers clean up and report it.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return vkvol::cli::run(argc, argv);
  } catch (const std::exception& e) {
    // The engine returns errors; this only catches what the standard library throws (bad_alloc).
    std::cerr << "vkvol: error: " << e.what() << std::endl;
    return 1;
  }
}
