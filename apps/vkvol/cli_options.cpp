#include "cli_options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <sstream>
#include <string_view>

#include "vkvol/scene.h"

namespace vkvol::cli {

namespace {

Error usage(const std::string& message) { return make_error(ErrorCode::InvalidArgument, message); }

std::string fmt(double v) {
  std::ostringstream ss;
  ss << v;
  return ss.str();
}

std::string fmt(glm::dvec3 v) { return fmt(v.x) + "," + fmt(v.y) + "," + fmt(v.z); }
std::string fmt(glm::dvec4 v) { return fmt(v.x) + "," + fmt(v.y) + "," + fmt(v.z) + "," + fmt(v.w); }

Result<std::int64_t> parse_integer(std::string_view flag, std::string_view text) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
    return usage(std::string(flag) + ": expected an integer, got '" + std::string(text) + "'");
  }
  return v;
}

Result<int> parse_int_in(std::string_view flag, std::string_view text, std::int64_t lo, std::int64_t hi) {
  VKVOL_ASSIGN(const std::int64_t v, parse_integer(flag, text));
  if (v < lo || v > hi) {
    return usage(std::string(flag) + ": " + std::string(text) + " is outside [" + std::to_string(lo) + ", " +
                 std::to_string(hi) + "]");
  }
  return static_cast<int>(v);
}

Result<double> parse_double(std::string_view flag, std::string_view text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty() || !std::isfinite(v)) {
    return usage(std::string(flag) + ": expected a finite number, got '" + std::string(text) + "'");
  }
  return v;
}

Result<std::vector<double>> parse_list(std::string_view flag, std::string_view text, std::size_t n) {
  std::vector<double> values;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string_view part = text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
    auto v = parse_double(flag, part);
    if (!v.ok()) break;
    values.push_back(*v);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (values.size() != n || std::count(text.begin(), text.end(), ',') != static_cast<std::ptrdiff_t>(n - 1)) {
    return usage(std::string(flag) + ": expected " + std::to_string(n) + " comma-separated numbers, got '" +
                 std::string(text) + "'");
  }
  return values;
}

Result<glm::dvec3> parse_vec3(std::string_view flag, std::string_view text) {
  VKVOL_ASSIGN(const std::vector<double> v, parse_list(flag, text, 3));
  return glm::dvec3(v[0], v[1], v[2]);
}

Result<glm::dvec3> parse_direction(std::string_view flag, std::string_view text) {
  VKVOL_ASSIGN(const glm::dvec3 v, parse_vec3(flag, text));
  if (!(glm::length(v) > 0.0)) return usage(std::string(flag) + ": must not be the zero vector");
  return v;
}

Result<glm::ivec2> parse_size(std::string_view flag, std::string_view text) {
  const std::size_t x = text.find('x');
  const auto bad = [&] { return usage(std::string(flag) + ": expected WxH (e.g. 512x512), got '" + std::string(text) + "'"); };
  if (x == std::string_view::npos) return bad();
  auto w = parse_integer(flag, text.substr(0, x));
  auto h = parse_integer(flag, text.substr(x + 1));
  if (!w.ok() || !h.ok()) return bad();
  const std::int64_t max = RenderSettings::kMaxImageSize;
  if (*w < 1 || *w > max || *h < 1 || *h > max) {
    return usage(std::string(flag) + ": width and height must be in [1, " + std::to_string(max) + "], got '" +
                 std::string(text) + "'");
  }
  return glm::ivec2(static_cast<int>(*w), static_cast<int>(*h));
}

Result<glm::dvec4> parse_background(std::string_view flag, std::string_view text) {
  if (text == "transparent") return glm::dvec4(0.0);
  VKVOL_ASSIGN(const std::vector<double> v, parse_list(flag, text, 4));
  if (v[0] < 0.0 || v[1] < 0.0 || v[2] < 0.0 || v[3] < 0.0 || v[3] > 1.0) {
    return usage(std::string(flag) + ": colour must be >= 0 and alpha in [0, 1], got '" + std::string(text) + "'");
  }
  return glm::dvec4(v[0], v[1], v[2], v[3]);
}

// One flag: its name, whether it takes a value, and what to do with it.
struct Flag {
  std::string_view name;
  bool takes_value;
  std::function<Result<void>(CliOptions&, std::string_view value)> apply;
};

std::vector<Flag> volume_flags() {
  return {
      {"--raw-dims", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(const std::vector<double> d, parse_list("--raw-dims", v, 3));
         glm::ivec3 dims;
         for (int a = 0; a < 3; ++a) {
           if (!(d[a] >= 1.0 && d[a] <= 1e9) || d[a] != std::floor(d[a])) {
             return usage("--raw-dims: expected 3 positive integers X,Y,Z, got '" + std::string(v) + "'");
           }
           dims[a] = static_cast<int>(d[a]);
         }
         o.raw_dims = dims;
         return {};
       }},
      {"--raw-type", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         for (const char* t : {"uint8", "int8", "uint16", "int16", "uint32", "int32", "float32", "float64"}) {
           if (v == t) {
             o.raw_type = std::string(v);
             return {};
           }
         }
         return usage("--raw-type: expected uint8, int8, uint16, int16, uint32, int32, float32 or float64, got '" +
                      std::string(v) + "'");
       }},
      {"--raw-spacing", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(const glm::dvec3 s, parse_vec3("--raw-spacing", v));
         if (!(s.x > 0.0 && s.y > 0.0 && s.z > 0.0)) return usage("--raw-spacing: every spacing must be > 0");
         o.raw_spacing = s;
         return {};
       }},
      {"--raw-origin", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.raw_origin, parse_vec3("--raw-origin", v));
         return {};
       }},
      {"--raw-big-endian", false,
       [](CliOptions& o, std::string_view) -> Result<void> {
         o.raw_big_endian = true;
         return {};
       }},
      {"--raw-header", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(const std::int64_t h, parse_integer("--raw-header", v));
         if (h < 0) return usage("--raw-header: must be >= 0");
         o.raw_header_bytes = static_cast<std::uint64_t>(h);
         return {};
       }},
      {"--component", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.component, parse_int_in("--component", v, 0, 1 << 20));
         return {};
       }},
  };
}

std::vector<Flag> render_flags() {
  std::vector<Flag> flags = {
      {"--volume", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         if (v.empty()) return usage("--volume: must not be empty");
         o.volume = std::string(v);
         return {};
       }},
      {"--tf", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         if (v.empty()) return usage("--tf: must not be empty");
         o.tf_path = std::string(v);
         return {};
       }},
      {"--technique", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         auto t = parse_technique(v);
         if (!t.ok()) return usage("--technique: " + t.error().message);
         o.technique = *t;
         return {};
       }},
      {"--slices", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.slices, parse_int_in("--slices", v, 1, RenderSettings::kMaxSlices));
         return {};
       }},
      {"--sample-distance", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(const double d, parse_double("--sample-distance", v));
         if (d < 0.0) return usage("--sample-distance: must be >= 0");
         o.sample_distance = d;
         return {};
       }},
      {"--error", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(const double e, parse_double("--error", v));
         if (!(e > 0.0 && e < 1.0))
           return usage("--error: a relative RMSE in (0, 1) such as 0.01, got '" + std::string(v) + "'");
         o.error_target = e;
         return {};
       }},
      {"--size", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.size, parse_size("--size", v));
         return {};
       }},
      {"--camera-dir", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.camera_dir, parse_direction("--camera-dir", v));
         return {};
       }},
      {"--camera-pos", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.camera_pos, parse_vec3("--camera-pos", v));
         return {};
       }},
      {"--camera-target", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.camera_target, parse_vec3("--camera-target", v));
         return {};
       }},
      {"--camera-up", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.camera_up, parse_direction("--camera-up", v));
         return {};
       }},
      {"--fov", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(const double f, parse_double("--fov", v));
         if (!(f > 0.0 && f < 180.0)) return usage("--fov: must be in (0, 180) degrees, got '" + std::string(v) + "'");
         o.fov_deg = f;
         return {};
       }},
      {"--ortho", false,
       [](CliOptions& o, std::string_view) -> Result<void> {
         o.ortho = true;
         return {};
       }},
      {"--background", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.background, parse_background("--background", v));
         return {};
       }},
      {"--precision", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         auto p = parse_precision(v);
         if (!p.ok()) return usage("--precision: " + p.error().message);
         o.precision = *p;
         return {};
       }},
      {"--exr-float", false,
       [](CliOptions& o, std::string_view) -> Result<void> {
         o.exr_float = true;
         return {};
       }},
      {"--device", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         o.device = std::string(v);
         return {};
       }},
      {"--validate", false,
       [](CliOptions& o, std::string_view) -> Result<void> {
         o.validate = true;
         return {};
       }},
      {"--reference", false,
       [](CliOptions& o, std::string_view) -> Result<void> {
         o.reference = true;
         return {};
       }},
      {"--reference-step", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.reference_step, parse_double("--reference-step", v));
         if (o.reference_step < 0.0) return usage("--reference-step: must be >= 0");
         return {};
       }},
      {"--quiet", false,
       [](CliOptions& o, std::string_view) -> Result<void> {
         o.quiet = true;
         return {};
       }},
      {"--explain", false,
       [](CliOptions& o, std::string_view) -> Result<void> {
         o.explain = true;
         return {};
       }},
      {"--explain-only", false,
       [](CliOptions& o, std::string_view) -> Result<void> {
         o.explain = o.explain_only = true;
         return {};
       }},
      {"--no-prune", false,
       [](CliOptions& o, std::string_view) -> Result<void> {
         o.no_prune = true;
         return {};
       }},
      {"-o", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         if (v.empty()) return usage("-o: must not be empty");
         o.outputs.emplace_back(v);
         return {};
       }},
      {"--light-dir", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.light_dir, parse_direction("--light-dir", v));
         return {};
       }},
      {"--light-pos", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.light_pos, parse_vec3("--light-pos", v));
         return {};
       }},
      {"--light-color", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(const glm::dvec3 c, parse_vec3("--light-color", v));
         if (c.x < 0.0 || c.y < 0.0 || c.z < 0.0) return usage("--light-color: components must be >= 0");
         o.light_color = c;
         return {};
       }},
      {"--light-intensity", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(const double i, parse_double("--light-intensity", v));
         if (i < 0.0) return usage("--light-intensity: must be >= 0");
         o.light_intensity = i;
         return {};
       }},
      {"--light-buffer", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(o.light_buffer, parse_size("--light-buffer", v));
         return {};
       }},
      {"--phase-g", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(const double g, parse_double("--phase-g", v));
         if (!(g > -1.0 && g < 1.0)) return usage("--phase-g: must be in (-1, 1), got '" + std::string(v) + "'");
         o.phase_g = g;
         return {};
       }},
      {"--termination-opacity", true,
       [](CliOptions& o, std::string_view v) -> Result<void> {
         VKVOL_ASSIGN(const double a, parse_double("--termination-opacity", v));
         if (!(a > 0.0 && a <= 1.0)) return usage("--termination-opacity: must be in (0, 1], got '" + std::string(v) + "'");
         o.termination_opacity = a;
         return {};
       }},
  };
  for (Flag& f : volume_flags()) flags.push_back(std::move(f));
  return flags;
}

std::vector<Flag> info_flags() {
  std::vector<Flag> flags = {
      {"--devices", false,
       [](CliOptions& o, std::string_view) -> Result<void> {
         o.list_devices = true;
         return {};
       }},
  };
  for (Flag& f : volume_flags()) flags.push_back(std::move(f));
  return flags;
}

// Parses the arguments after the command word. `positional` receives the one allowed operand.
Result<void> parse_flags(const std::vector<std::string>& args, std::size_t first, const std::vector<Flag>& flags,
                         const char* command, std::string& positional, CliOptions& options) {
  bool only_operands = false;
  for (std::size_t i = first; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (!only_operands && (arg == "-h" || arg == "--help")) {
      options.help = true;
      continue;
    }
    if (!only_operands && arg == "--") {
      only_operands = true;
      continue;
    }
    if (only_operands || arg.empty() || arg[0] != '-' || arg == "-") {
      if (!positional.empty()) {
        return usage(std::string("vkvol ") + command + ": unexpected argument '" + arg + "'");
      }
      positional = arg;
      continue;
    }
    // --flag=value is accepted as well as --flag value.
    std::string_view name = arg;
    std::optional<std::string_view> inline_value;
    if (const std::size_t eq = name.find('='); eq != std::string_view::npos && name.rfind("--", 0) == 0) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const Flag* flag = nullptr;
    for (const Flag& f : flags) {
      if (f.name == name) flag = &f;
    }
    if (flag == nullptr) {
      return usage(std::string("vkvol ") + command + ": unknown option '" + std::string(name) +
                   "' (see vkvol " + command + " --help)");
    }
    std::string_view value;
    if (flag->takes_value) {
      if (inline_value) {
        value = *inline_value;
      } else if (i + 1 < args.size()) {
        value = args[++i];
      } else {
        return usage(std::string(name) + ": missing value");
      }
    } else if (inline_value) {
      return usage(std::string(name) + ": takes no value");
    }
    VKVOL_TRY(flag->apply(options, value));
  }
  return {};
}

}  // namespace

Result<CliOptions> parse_command_line(const std::vector<std::string>& args) {
  CliOptions options;
  if (args.empty()) return options;  // Command::None: the caller prints help and exits 2
  const std::string& first = args[0];
  if (first == "-h" || first == "--help" || first == "help") {
    options.command = Command::Help;
    return options;
  }
  if (first == "--version") {
    options.command = Command::Version;
    return options;
  }
  if (first == "render") {
    options.command = Command::Render;
    VKVOL_TRY(parse_flags(args, 1, render_flags(), "render", options.scene_path, options));
    // --error chooses the slice count and the precision itself.
    if (options.error_target && (options.slices || options.sample_distance || options.precision))
      return usage("--error chooses slices and precision: it excludes --slices, --sample-distance and --precision");
    if (options.error_target && options.reference) return usage("--error needs the GPU renderer, not --reference");
    return options;
  }
  if (first == "info") {
    options.command = Command::Info;
    VKVOL_TRY(parse_flags(args, 1, info_flags(), "info", options.info_source, options));
    if (!options.help && options.info_source.empty() && !options.list_devices) {
      return usage("vkvol info: expected a volume (FILE or demo:NAME) or --devices");
    }
    return options;
  }
  if (first == "switching-report") {
    options.command = Command::SwitchingReport;
    options.command_args.assign(args.begin() + 1, args.end());
    return options;
  }
  if (first == "bench") {
    options.command = Command::Bench;
    options.command_args.assign(args.begin() + 1, args.end());
    return options;
  }
  if (!first.empty() && first[0] == '-') return usage("unknown option '" + first + "' (see vkvol --help)");
  return usage("unknown command '" + first + "' (expected render, info, switching-report or bench; see vkvol --help)");
}

namespace {

std::string render_section() {
  const Scene s;
  const RenderSettings& r = s.render;
  std::ostringstream h;
  h << "vkvol render [SCENE.json] [options] -o OUT.png|OUT.exr\n"
       "  Renders a volume. Flags override the scene file; without one, these defaults apply.\n"
       "  -o FILE                 output image, .png (8-bit sRGB) or .exr (linear, premultiplied)\n"
       "                          [default: the scene's \"output\"; required without one]\n"
       "  --volume FILE|demo:NAME volume file or built-in volume [default: "
    << s.volume
    << "]\n"
       "  --tf FILE               transfer function JSON [default: a warm ramp over the data range]\n"
       "  --technique NAME        view-aligned, axis-aligned or half-angle [default: "
    << to_string(r.technique)
    << "]\n"
       "  --slices N              slices across the volume's depth [default: "
    << r.slices
    << "]\n"
       "  --sample-distance D     world distance between slices; > 0 overrides --slices [default: 0]\n"
       "  --error E               choose slices, precision and light buffer so the relative RMSE against\n"
       "                          the converged reference stays under E (e.g. 0.01), from calibration\n"
       "                          renders; excludes --slices, --sample-distance, --precision [default: off]\n"
       "  --size WxH              image size [default: "
    << r.width << "x" << r.height
    << "]\n"
       "  --camera-dir X,Y,Z      view direction; the camera is fitted to the volume [default: "
    << fmt(s.camera.direction)
    << "]\n"
       "  --camera-pos X,Y,Z      explicit eye position [default: none (fitted)]\n"
       "  --camera-target X,Y,Z   point looked at [default: the volume's centre]\n"
       "  --camera-up X,Y,Z       up direction [default: "
    << fmt(s.camera.up)
    << "]\n"
       "  --fov DEG               vertical field of view [default: "
    << s.camera.fov_y_deg
    << "]\n"
       "  --ortho                 orthographic projection [default: off (perspective)]\n"
       "  --background R,G,B,A|transparent  straight RGBA [default: "
    << fmt(r.background)
    << "]\n"
       "  --precision 8|16f|32f   eye buffer format [default: "
    << to_string(r.precision)
    << "]\n"
       "  --exr-float             write 32-bit float EXR pixels [default: off (half)]\n"
       "  --device NAME|INDEX     Vulkan device (see vkvol info --devices) [default: $VKVOL_DEVICE, else\n"
       "                          discrete > integrated > cpu]\n"
       "  --validate              Khronos validation; any message fails the run [default: off]\n"
       "  --reference             render with the CPU reference instead of the GPU [default: off]\n"
       "  --reference-step D      reference ray-march step, world units [default: 0 (a quarter voxel)]\n"
       "  --quiet                 no progress lines on stderr [default: off]\n"
       "  --explain               print the render plan (passes, terms and why, buffers, device memory,\n"
       "                          slices after skipping) to stdout, then render [default: off]\n"
       "  --explain-only          print the render plan and render nothing (no -o needed) [default: off]\n"
       "  --no-prune              keep every term of the technique (the full model) [default: off]\n"
       "  --termination-opacity A front-to-back eye passes stop a pixel once its alpha reaches A, in (0, 1];\n"
       "                          1 turns early ray termination off [default: "
    << r.termination_opacity << "]\n";
  return h.str();
}

std::string info_section() {
  return "vkvol info FILE|demo:NAME [options]\n"
         "  Prints dims, spacing, box, type, value range and memory of a volume.\n"
         "vkvol info --devices\n"
         "  --devices               list the Vulkan devices instead [default: off]\n";
}

std::string volume_help_text() {
  const RawLayout raw;
  std::ostringstream h;
  h << "  Volume loading (render and info):\n"
       "  --raw-dims X,Y,Z        dims of a headerless .raw file [default: none; required for .raw]\n"
       "  --raw-type T            uint8 int8 uint16 int16 uint32 int32 float32 float64 [default: none;\n"
       "                          required for .raw]\n"
       "  --raw-spacing X,Y,Z     voxel spacing [default: "
    << fmt(raw.spacing)
    << "]\n"
       "  --raw-origin X,Y,Z      position of voxel (0,0,0) [default: "
    << fmt(raw.origin)
    << "]\n"
       "  --raw-big-endian        big-endian samples [default: off (little-endian)]\n"
       "  --raw-header BYTES      bytes to skip before the data [default: "
    << raw.header_bytes
    << "]\n"
       "  --component N           component of multi-component data [default: none; single component\n"
       "                          required]\n";
  return h.str();
}

}  // namespace

std::string render_help_text() { return render_section() + "\n" + volume_help_text(); }
std::string info_help_text() { return info_section() + "\n" + volume_help_text(); }

std::string help_text() {
  return "vkvol: slice-based volume rendering on Vulkan\n\n"
         "Usage:\n" +
         render_section() + "\n" + info_section() + "\n" +
         "vkvol switching-report [SCENE.json] [options]\n"
         "  Axis- vs view-aligned across a stack switch (see vkvol switching-report --help).\n\n"
         "vkvol bench [SCENE.json ...] [options]\n"
         "  Speed against error over a sweep of settings (see vkvol bench --help).\n\n" +
         volume_help_text() +
         "\n"
         "  -h, --help              this help [default: off]\n"
         "  --version               print the version [default: off]\n\n"
         "Built-in volumes: demo:cloud, demo:marschner-lobb, demo:shell, each with ?n=N [default n: 64].\n"
         "Exit status: 0 success, 1 runtime failure, 2 usage error.\n";
}

}  // namespace vkvol::cli
