#include "bench.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>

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

// The default scene: the demo cloud of scenes/demo.json at the 256³ the performance targets name.
constexpr std::string_view kDefaultScene = R"({
  "volume": "demo:cloud?n=256",
  "transfer_function": {
    "reference_length": 0.02, "value_space": "normalized",
    "points": [
      {"value": 0.00, "color": [1.00, 1.00, 1.00], "alpha": 0.00},
      {"value": 0.05, "color": [0.95, 0.97, 1.00], "alpha": 0.00},
      {"value": 0.30, "color": [0.97, 0.98, 1.00], "alpha": 0.10},
      {"value": 1.00, "color": [1.00, 1.00, 1.00], "alpha": 0.35}
    ]
  },
  "camera": {"projection": "perspective", "direction": [-0.35, -0.15, -1.0], "fov_deg": 24},
  "lights": [{"type": "directional", "direction": [0.6, -0.7, -0.4], "color": [1.0, 0.92, 0.8], "intensity": 25.0}],
  "image": {"width": 512, "height": 512},
  "background": [0.05, 0.09, 0.18, 1.0]
})";

struct BenchOptions {
  bool help = false, quick = false, no_ceiling = false;
  std::vector<std::string> scenes;  // empty: the built-in demo cloud scene
  std::optional<std::string> volume;
  std::optional<std::vector<Technique>> techniques;
  std::optional<std::vector<int>> slices;
  std::optional<std::vector<Precision>> precisions;
  std::optional<std::vector<double>> light_scales;  // light buffer side / image side
  std::optional<glm::ivec2> size;
  glm::ivec2 error_size{128, 128};
  std::optional<int> frames;
  int warmup = 2;  // the third identical frame is the first that replays recorded commands
  std::string reference_path;       // --reference FILE.exr
  double reference_step = 0.0;      // 0: the reference's default
  std::string out_dir = "out/bench", cache_dir = "out/bench-cache";
  // --ablate: each names an optimisation measured also without it (variant "no …"); "plan"
  // measures the engine with every one off ("unplanned").
  std::vector<std::string> ablations;
  std::string device;
  // --error-targets: per target, the settings choose_for_error picks replace the slices,
  // precision and light-buffer axes.
  std::vector<double> error_targets;
};

int fail(const std::string& message, int code) {
  std::cerr << "\nvkvol: error: " << message << std::endl;
  return code;
}

Error bad(const std::string& m) { return make_error(ErrorCode::InvalidArgument, m); }

Result<double> number(std::string_view flag, std::string_view text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    return bad(std::string(flag) + ": expected a finite number, got '" + std::string(text) + "'");
  return v;
}

Result<int> integer(std::string_view flag, std::string_view text, int lo, int hi) {
  int v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi)
    return bad(std::string(flag) + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
               "], got '" + std::string(text) + "'");
  return v;
}

Result<glm::ivec2> size(std::string_view flag, std::string_view text) {
  const std::size_t x = text.find('x');
  if (x == std::string_view::npos) return bad(std::string(flag) + ": expected WxH, got '" + std::string(text) + "'");
  VKVOL_ASSIGN(const int w, integer(flag, text.substr(0, x), 1, RenderSettings::kMaxImageSize));
  VKVOL_ASSIGN(const int h, integer(flag, text.substr(x + 1), 1, RenderSettings::kMaxImageSize));
  return glm::ivec2(w, h);
}

std::vector<std::string_view> split(std::string_view text) {
  std::vector<std::string_view> out;
  while (true) {
    const std::size_t comma = text.find(',');
    out.push_back(text.substr(0, comma));
    if (comma == std::string_view::npos) return out;
    text = text.substr(comma + 1);
  }
}

// One axis of the sweep from its list: "slices=64,128", "precision=16f,8", ...
Result<void> parse_axis(std::string_view axis, std::string_view list, BenchOptions& o) {
  const std::string flag = "--sweep " + std::string(axis);
  if (axis == "technique") {
    std::vector<Technique> v;
    for (auto w : split(list)) {
      auto t = parse_technique(w);
      if (!t.ok()) return bad(flag + ": " + t.error().message);
      v.push_back(*t);
    }
    o.techniques = v;
  } else if (axis == "slices") {
    std::vector<int> v;
    for (auto w : split(list)) {
      VKVOL_ASSIGN(const int n, integer(flag, w, 1, RenderSettings::kMaxSlices));
      v.push_back(n);
    }
    o.slices = v;
  } else if (axis == "precision") {
    std::vector<Precision> v;
    for (auto w : split(list)) {
      auto p = parse_precision(w);
      if (!p.ok()) return bad(flag + ": " + p.error().message);
      v.push_back(*p);
    }
    o.precisions = v;
  } else if (axis == "light-buffer") {
    std::vector<double> v;
    for (auto w : split(list)) {
      VKVOL_ASSIGN(const double s, number(flag, w));
      if (!(s > 0.0 && s <= 4.0)) return bad(flag + ": a fraction of the image size in (0, 4], got '" + std::string(w) + "'");
      v.push_back(s);
    }
    o.light_scales = v;
  } else {
    return bad("--sweep: unknown axis '" + std::string(axis) + "' (technique, slices, precision, light-buffer)");
  }
  return {};
}

Result<BenchOptions> parse(const std::vector<std::string>& args) {
  BenchOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string_view arg = args[i];
    if (arg == "-h" || arg == "--help") {
      o.help = true;
      continue;
    }
    if (arg == "--quick") {
      o.quick = true;
      continue;
    }
    if (arg == "--no-ceiling") {
      o.no_ceiling = true;
      continue;
    }
    if (arg.empty() || arg[0] != '-') {
      o.scenes.emplace_back(arg);
      continue;
    }
    std::string_view name = arg, value;
    bool inline_value = false;
    if (const std::size_t eq = name.find('='); eq != std::string_view::npos && name.substr(0, eq) != "--sweep") {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    if (!inline_value) {
      if (i + 1 >= args.size()) return bad(std::string(name) + ": missing value");
      value = args[++i];
    }
    if (name == "--sweep") {
      const std::size_t eq = value.find('=');
      if (eq == std::string_view::npos) return bad("--sweep: expected AXIS=LIST, got '" + std::string(value) + "'");
      VKVOL_TRY(parse_axis(value.substr(0, eq), value.substr(eq + 1), o));
    } else if (name == "--volume") {
      o.volume = std::string(value);
    } else if (name == "--size") {
      VKVOL_ASSIGN(o.size, size(name, value));
    } else if (name == "--error-size") {
      VKVOL_ASSIGN(o.error_size, size(name, value));
    } else if (name == "--frames") {
      VKVOL_ASSIGN(o.frames, integer(name, value, 1, 1000));
    } else if (name == "--warmup") {
      VKVOL_ASSIGN(o.warmup, integer(name, value, 0, 100));
    } else if (name == "--reference") {
      o.reference_path = std::string(value);
    } else if (name == "--reference-step") {
      VKVOL_ASSIGN(o.reference_step, number(name, value));
      if (o.reference_step < 0.0) return bad("--reference-step: must be >= 0");
    } else if (name == "--out") {
      o.out_dir = std::string(value);
    } else if (name == "--cache") {
      o.cache_dir = std::string(value);
    } else if (name == "--ablate") {
      for (auto w : split(value)) {
        if (w != "tight" && w != "bricks" && w != "termination" && w != "replay" && w != "prune" && w != "plan")
          return bad("--ablate: expected tight, bricks, termination, replay, prune or plan, got '" + std::string(w) + "'");
        if (std::find(o.ablations.begin(), o.ablations.end(), w) == o.ablations.end()) o.ablations.emplace_back(w);
      }
    } else if (name == "--device") {
      o.device = std::string(value);
    } else if (name == "--error-targets") {
      o.error_targets.clear();
      for (auto w : split(value)) {
        VKVOL_ASSIGN(const double t, number(name, w));
        if (!(t > 0.0 && t < 1.0)) return bad("--error-targets: each a relative RMSE in (0, 1), got '" + std::string(w) + "'");
        o.error_targets.push_back(t);
      }
    } else {
      return bad("vkvol bench: unknown option '" + std::string(name) + "' (see vkvol bench --help)");
    }
  }
  if (!o.error_targets.empty() && (o.slices || o.precisions || o.light_scales))
    return bad("--error-targets chooses slices, precision and light buffer: it excludes those --sweep axes");
  return o;
}

// ---- the sweep -------------------------------------------------------------------------------

struct SceneCase {
  std::string name, volume_spec;
  Scene scene;
  Volume volume;
  TransferFunction tf;
  std::vector<Light> lights;
  double ceiling_trivial = 0.0, ceiling_fetch = 0.0;  // fragments per second
};

struct Point {
  std::string scene;
  Technique technique = Technique::ViewAligned;
  int width = 0, height = 0, slices = 0;
  Precision precision = Precision::Float16;
  double light_scale = 0.0;  // 0: no light buffer
  int light_w = 0, light_h = 0;
  // The engine's optimisations for this point: "planned" (all on) or one `--ablate` variant.
  std::string variant = "planned";
  EngineTuning tuning;
  // measured
  int slices_drawn = 0, frames = 0;
  double gpu_med = 0, gpu_min = 0, gpu_max = 0, host_med = 0, host_min = 0, host_max = 0;
  double eye_ms = 0, light_ms = 0, other_ms = 0;
  double fragments = 0, fragments_per_s = 0, ceiling_fraction = 0, fetch_fraction = 0, drawn_box_fraction = 1;
  double rel_rmse = 0, psnr = 0, max_abs[4] = {0, 0, 0, 0};
  std::uint64_t device_bytes = 0;
  bool pareto = false;
  bool replayed = false;  // the timed frames resubmitted recorded commands
  // --error-targets: the target (0: a sweep point), what the choice predicted and its cost.
  double error_target = 0, predicted_error = 0, calibration_ms = 0;
};

struct Stat {
  double med, min, max;
};
Stat summarize(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  const double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return {med, v.front(), v.back()};
}

std::string technique_name(Technique t) { return to_string(t); }
std::string precision_name(Precision p) { return to_string(p); }

// 64-bit FNV-1a: the cache key of a reference image.
struct Hasher {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  void num(double v) { bytes(&v, sizeof v); }
  void vec(glm::dvec3 v) { num(v.x), num(v.y), num(v.z); }
  void text(std::string_view s) { bytes(s.data(), s.size()), num(double(s.size())); }
};

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// The reference's optical model: emission–absorption (view- and axis-aligned), single scattering
// (half-angle) or translucency; techniques sharing a model share reference images.
int reference_model(Technique t) { return t == Technique::HalfAngle ? 1 : t == Technique::Translucent ? 2 : 0; }
bool lit(Technique t) { return reference_model(t) != 0; }

// Everything the reference image depends on: the voxels, the baked table, camera, lights, size,
// background and the reference's own settings.
std::string reference_key(const SceneCase& c, const Camera& camera, const RenderSettings& s,
                          const ReferenceOptions& ro) {
  Hasher h;
  h.text("vkvol-reference-v2");
  h.bytes(c.volume.data(), c.volume.size_bytes());
  const glm::ivec3 d = c.volume.dims();
  h.num(d.x), h.num(d.y), h.num(d.z), h.vec(c.volume.spacing()), h.vec(c.volume.origin());
  h.num(double(int(c.volume.type())));
  const TransferTable table = c.tf.bake(c.volume.value_min(), c.volume.value_max());
  h.bytes(table.entries.data(), table.entries.size() * sizeof(table.entries[0]));
  h.num(table.domain_min), h.num(table.domain_max);
  h.vec(camera.position), h.vec(camera.target), h.vec(camera.up);
  h.num(double(int(camera.projection))), h.num(camera.fov_y_deg), h.num(camera.ortho_height);
  h.num(camera.near_plane), h.num(camera.far_plane);
  h.num(s.width), h.num(s.height), h.num(s.background.r), h.num(s.background.g), h.num(s.background.b);
  h.num(s.background.a);
  h.num(double(reference_model(s.technique)));
  if (reference_model(s.technique) == 2) {
    h.bytes(table.indirect.data(), table.indirect.size() * sizeof(glm::vec4));
    h.num(c.tf.surface.weight), h.num(c.tf.surface.gradient_low), h.num(c.tf.surface.gradient_high);
    h.num(c.tf.surface.specular), h.num(c.tf.surface.shininess);
    h.num(c.tf.indirect.blur_angle_deg), h.num(c.tf.indirect.blur_reference_distance);
    h.num(double(int(c.tf.indirect.rule)));
  }
  if (lit(s.technique)) {
    h.num(s.phase_g);
    for (const Light& l : c.lights)
      h.num(double(int(l.type))), h.vec(l.direction), h.vec(l.position), h.vec(l.color), h.num(l.intensity);
  }
  h.num(ro.step_world), h.num(ro.light_step_world), h.num(ro.light_rays);
  return hex(h.h);
}

std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown CPU";
}

std::string fmt(double v, int precision = 4) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "nan";
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

// Progress bar on stderr with an estimate of time left from the work done so far.
class Progress {
 public:
  explicit Progress(double total) : total_(total), start_(std::chrono::steady_clock::now()), tty_(::isatty(2)) {}
  void update(double done, const std::string& what) {
    const double elapsed = seconds();
    const double frac = total_ > 0 ? std::min(done / total_, 1.0) : 1.0;
    const double eta = done > 0 ? elapsed * (total_ - done) / done : 0.0;
    constexpr int kWidth = 30;
    const int filled = int(frac * kWidth);
    std::string bar(std::size_t(filled), '#');
    bar.resize(kWidth, '.');
    char line[256];
    std::snprintf(line, sizeof line, "[%s] %3d%% %5.0fs elapsed, ~%4.0fs left  %s", bar.c_str(), int(frac * 100),
                  elapsed, eta, what.c_str());
    std::cerr << (tty_ ? "\r" : "") << line << (tty_ ? "\033[K" : "\n") << std::flush;
  }
  void finish() {
    if (tty_) std::cerr << "\n";
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double total_;
  std::chrono::steady_clock::time_point start_;
  bool tty_;
};

// Marks, per scene, technique and variant, the points no other point beats in
// both time and error.
void mark_pareto(std::vector<Point>& points) {
  for (Point& p : points) {
    p.pareto = p.error_target == 0;  // error-target points are reported on their own
    if (!p.pareto) continue;
    for (const Point& q : points) {
      if (&q == &p || q.scene != p.scene || q.technique != p.technique || q.variant != p.variant || q.error_target != 0)
        continue;
      const bool no_worse = q.gpu_med <= p.gpu_med && q.rel_rmse <= p.rel_rmse;
      const bool better = q.gpu_med < p.gpu_med || q.rel_rmse < p.rel_rmse;
      if (no_worse && better) {
        p.pareto = false;
        break;
      }
    }
  }
}

// ---- outputs -----------------------------------------------------------------------------------

const char* kCsvHeader =
    "scene,technique,width,height,slices,slices_drawn,precision,light_scale,light_width,light_height,"
    "tight_bounds,frames,gpu_ms_median,gpu_ms_min,gpu_ms_max,host_ms_median,host_ms_min,host_ms_max,eye_ms,"
    "light_ms,other_ms,fragments,fragments_per_s,ceiling_fraction,fetch_ceiling_fraction,drawn_box_fraction,"
    "rel_rmse,psnr_db,max_abs_r,max_abs_g,max_abs_b,max_abs_a,device_bytes,pareto,error_target,predicted_error,"
    "target_met,calibration_ms,variant,replayed";

std::vector<std::string> row(const Point& p) {
  return {p.scene,
          technique_name(p.technique),
          std::to_string(p.width),
          std::to_string(p.height),
          std::to_string(p.slices),
          std::to_string(p.slices_drawn),
          precision_name(p.precision),
          fmt(p.light_scale),
          std::to_string(p.light_w),
          std::to_string(p.light_h),
          p.tuning.tight_bounds ? "1" : "0",
          std::to_string(p.frames),
          fmt(p.gpu_med, 6),
          fmt(p.gpu_min, 6),
          fmt(p.gpu_max, 6),
          fmt(p.host_med, 6),
          fmt(p.host_min, 6),
          fmt(p.host_max, 6),
          fmt(p.eye_ms, 6),
          fmt(p.light_ms, 6),
          fmt(p.other_ms, 6),
          fmt(p.fragments, 8),
          fmt(p.fragments_per_s, 6),
          fmt(p.ceiling_fraction, 4),
          fmt(p.fetch_fraction, 4),
          fmt(p.drawn_box_fraction, 4),
          fmt(p.rel_rmse, 6),
          fmt(p.psnr, 5),
          fmt(p.max_abs[0], 5),
          fmt(p.max_abs[1], 5),
          fmt(p.max_abs[2], 5),
          fmt(p.max_abs[3], 5),
          std::to_string(p.device_bytes),
          p.pareto ? "1" : "0",
          // Empty (JSON null) on sweep points.
          p.error_target > 0 ? fmt(p.error_target) : "",
          p.error_target > 0 ? fmt(p.predicted_error, 6) : "",
          p.error_target > 0 ? (p.rel_rmse <= p.error_target ? "1" : "0") : "",
          p.error_target > 0 ? fmt(p.calibration_ms, 6) : "",
          p.variant,
          p.replayed ? "1" : "0"};
}

// Writes through a temporary file and a rename, so a failure leaves no half-written output.
Result<void> write_text(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) return make_error(ErrorCode::Io, "could not write '" + path.string() + "'");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return make_error(ErrorCode::Io, "could not write '" + path.string() + "': " + ec.message());
  return {};
}

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "\"";
}

std::string csv_text(const std::vector<Point>& points) {
  std::string out = std::string(kCsvHeader) + "\n";
  for (const Point& p : points) {
    const auto r = row(p);
    for (std::size_t i = 0; i < r.size(); ++i) out += (i ? "," : "") + r[i];
    out += "\n";
  }
  return out;
}

std::string json_text(const std::vector<Point>& points, const std::vector<SceneCase>& cases,
                      const std::string& device, const std::string& cpu) {
  std::vector<std::string> header;
  std::string h(kCsvHeader);
  for (auto w : split(h)) header.emplace_back(w);
  std::ostringstream out;
  out << "{\n  \"vkvol\": " << json_string(version_string()) << ",\n  \"device\": " << json_string(device)
      << ",\n  \"cpu\": " << json_string(cpu) << ",\n  \"ceilings\": [";
  for (std::size_t i = 0; i < cases.size(); ++i)
    out << (i ? ", " : "") << "{\"scene\": " << json_string(cases[i].name)
        << ", \"trivial_fragments_per_s\": " << fmt(cases[i].ceiling_trivial, 6)
        << ", \"fetch_fragments_per_s\": " << fmt(cases[i].ceiling_fetch, 6) << "}";
  out << "],\n  \"points\": [\n";
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto r = row(points[i]);
    out << "    {";
    for (std::size_t k = 0; k < r.size(); ++k) {
      const bool text = k == 0 || k == 1 || k == 6;
      const bool finite_number = r[k] != "inf" && r[k] != "nan" && !r[k].empty();
      out << (k ? ", " : "") << json_string(header[k]) << ": "
          << (text ? json_string(r[k]) : finite_number ? r[k] : "null");
    }
    out << "}" << (i + 1 < points.size() ? "," : "") << "\n";
  }
  out << "  ]\n}\n";
  return out.str();
}

std::string light_text(const Point& p) {
  if (p.light_w == 0) return "–";
  return std::to_string(p.light_w) + "²";
}

std::string markdown_text(const std::vector<Point>& points, const std::vector<SceneCase>& cases,
                          const std::string& device, const std::string& cpu) {
  std::ostringstream out;
  out << "Device: " << device << "; CPU: " << cpu << ". GPU ms: median (min–max) of the timed frames; "
      << "eye/light/other: one extra frame with a timestamp pair around every pass; error against the converged "
         "CPU reference; ceiling: achieved fragments/s over the trivial shader's; ★ Pareto front per technique.\n\n";
  for (const SceneCase& c : cases) {
    out << "### " << c.name << " (" << c.volume_spec << ")\n\n";
    if (c.ceiling_trivial > 0)
      out << "Throughput ceiling: trivial shader " << fmt(c.ceiling_trivial / 1e6, 4) << " Mfragments/s, volume fetch "
          << fmt(c.ceiling_fetch / 1e6, 4) << " Mfragments/s.\n\n";
    bool sweep = false;  // --error-targets alone has no sweep points
    for (const Point& p : points) sweep = sweep || (p.scene == c.name && p.error_target == 0);
    if (sweep)
      out << "| technique | slices | prec. | light | variant | GPU ms | host ms | eye / light / other ms | rel. RMSE | "
             "PSNR dB | max abs (rgb) | MiB | ceiling | |\n"
             "|---|---:|---|---|---|---|---:|---|---:|---:|---|---:|---:|---|\n";
    for (const Point& p : points) {
      if (p.scene != c.name || p.error_target > 0) continue;
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "| %s | %d | %s | %s | %s | %.0f (%.0f–%.0f) | %.0f | %.0f / %.0f / %.0f | %.2f%% | %.1f | "
                    "%.3f %.3f %.3f | %.0f | %.0f%% | %s |\n",
                    technique_name(p.technique).c_str(), p.slices, precision_name(p.precision).c_str(),
                    light_text(p).c_str(), p.variant.c_str(), p.gpu_med, p.gpu_min, p.gpu_max, p.host_med,
                    p.eye_ms, p.light_ms, p.other_ms, 100.0 * p.rel_rmse, p.psnr, p.max_abs[0], p.max_abs[1],
                    p.max_abs[2], double(p.device_bytes) / (1024.0 * 1024.0), 100.0 * p.ceiling_fraction,
                    p.pareto ? "★" : "");
      out << buf;
    }
    if (sweep) out << "\n";
    bool targets = false;
    for (const Point& p : points) targets = targets || (p.scene == c.name && p.error_target > 0);
    if (!targets) continue;
    out << "Error targets (`--error-targets`): the settings `choose_for_error` picked, its predicted error and the "
           "measured one.\n\n"
           "| technique | target | slices | prec. | light | variant | predicted | measured | met | GPU ms | calibration ms |\n"
           "|---|---:|---:|---|---|---|---:|---:|---|---:|---:|\n";
    for (const Point& p : points) {
      if (p.scene != c.name || p.error_target == 0) continue;
      char buf[512];
      std::snprintf(buf, sizeof buf, "| %s | %.3g%% | %d | %s | %s | %s | %.3g%% | %.3g%% | %s | %.0f | %.0f |\n",
                    technique_name(p.technique).c_str(), 100.0 * p.error_target, p.slices,
                    precision_name(p.precision).c_str(), light_text(p).c_str(), p.variant.c_str(),
                    100.0 * p.predicted_error, 100.0 * p.rel_rmse, p.rel_rmse <= p.error_target ? "yes" : "no",
                    p.gpu_med, p.calibration_ms);
      out << buf;
    }
    out << "\n";
  }
  return out.str();
}

// Speed (x, GPU ms per frame, log) against error (y, relative RMSE, log), one colour per
// technique; the Pareto front of each technique joined by a line, its points labelled with the
// slice count. Filled circle 16f, hollow circle 32f, square 8-bit; smaller marks for reduced
// light buffers.
std::string svg_text(const std::vector<Point>& all, const std::string& scene, const std::string& subtitle) {
  std::vector<const Point*> pts;
  for (const Point& p : all)
    if (p.scene == scene && p.gpu_med > 0 && p.rel_rmse > 0 && std::isfinite(p.rel_rmse)) pts.push_back(&p);
  const double W = 760, H = 500, L = 80, R = 170, T = 50, B = 60;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Point* p : pts) {
    x0 = std::min(x0, std::log10(p->gpu_med)), x1 = std::max(x1, std::log10(p->gpu_med));
    y0 = std::min(y0, std::log10(p->rel_rmse)), y1 = std::max(y1, std::log10(p->rel_rmse));
  }
  if (pts.empty()) x0 = 0, x1 = 1, y0 = -3, y1 = 0;
  x0 = std::floor(x0 * 4) / 4 - 0.05, x1 = std::ceil(x1 * 4) / 4 + 0.05;
  y0 = std::floor(y0 * 4) / 4 - 0.05, y1 = std::ceil(y1 * 4) / 4 + 0.05;
  if (x1 - x0 < 0.5) x1 = x0 + 0.5;
  if (y1 - y0 < 0.5) y1 = y0 + 0.5;
  auto X = [&](double ms) { return L + (std::log10(ms) - x0) / (x1 - x0) * (W - L - R); };
  auto Y = [&](double e) { return T + (y1 - std::log10(e)) / (y1 - y0) * (H - T - B); };
  auto colour = [](Technique t) {
    if (t == Technique::ViewAligned) return "#1f77b4";
    if (t == Technique::HalfAngle) return "#d62728";
    if (t == Technique::AxisAligned) return "#2ca02c";
    return "#7f7f7f";
  };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << L << "\" y=\"22\" font-size=\"15\">" << scene << ": speed against error</text>\n"
    << "<text x=\"" << L << "\" y=\"38\" fill=\"#555\">" << subtitle << "</text>\n";
  // Decade and half-decade grid lines with labels.
  for (double e = std::ceil(x0 * 2) / 2; e <= x1; e += 0.5) {
    const double x = L + (e - x0) / (x1 - x0) * (W - L - R);
    s << "<line x1=\"" << x << "\" y1=\"" << T << "\" x2=\"" << x << "\" y2=\"" << H - B << "\" stroke=\"#ddd\"/>\n"
      << "<text x=\"" << x << "\" y=\"" << H - B + 16 << "\" text-anchor=\"middle\">" << fmt(std::pow(10.0, e), 3)
      << "</text>\n";
  }
  for (double e = std::ceil(y0 * 2) / 2; e <= y1; e += 0.5) {
    const double y = T + (y1 - e) / (y1 - y0) * (H - T - B);
    s << "<line x1=\"" << L << "\" y1=\"" << y << "\" x2=\"" << W - R << "\" y2=\"" << y << "\" stroke=\"#ddd\"/>\n"
      << "<text x=\"" << L - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << fmt(100.0 * std::pow(10.0, e), 3)
      << "%</text>\n";
  }
  s << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
    << "\" fill=\"none\" stroke=\"#333\"/>\n"
    << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 18 << "\" text-anchor=\"middle\">GPU time per frame (ms, log)"
    << "</text>\n<text transform=\"translate(18," << (T + H - B) / 2
    << ") rotate(-90)\" text-anchor=\"middle\">relative RMSE vs reference (log)</text>\n";
  // Pareto fronts.
  for (Technique t : {Technique::ViewAligned, Technique::AxisAligned, Technique::HalfAngle}) {
    std::vector<const Point*> front;
    for (const Point* p : pts)
      if (p->technique == t && p->pareto && p->variant == "planned") front.push_back(p);
    std::sort(front.begin(), front.end(), [](const Point* a, const Point* b) { return a->gpu_med < b->gpu_med; });
    if (front.size() > 1) {
      s << "<polyline fill=\"none\" stroke=\"" << colour(t) << "\" stroke-width=\"2\" stroke-opacity=\"0.6\" points=\"";
      for (const Point* p : front) s << X(p->gpu_med) << "," << Y(p->rel_rmse) << " ";
      s << "\"/>\n";
    }
    for (const Point* p : front)
      s << "<text x=\"" << X(p->gpu_med) + 7 << "\" y=\"" << Y(p->rel_rmse) - 6 << "\" fill=\"" << colour(t)
        << "\" font-size=\"10\">" << p->slices << "</text>\n";
  }
  for (const Point* p : pts) {
    const double x = X(p->gpu_med), y = Y(p->rel_rmse);
    const double r = (p->light_scale > 0 && p->light_scale < 1.0) ? 3.0 : 4.5;
    const std::string c = colour(p->technique);
    const std::string stroke = p->pareto ? "#000" : c;
    if (p->precision == Precision::Unorm8) {
      s << "<rect x=\"" << x - r << "\" y=\"" << y - r << "\" width=\"" << 2 * r << "\" height=\"" << 2 * r
        << "\" fill=\"" << c << "\" stroke=\"" << stroke << "\"/>\n";
    } else {
      s << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << r << "\" fill=\""
        << (p->precision == Precision::Float32 ? "white" : c) << "\" stroke=\"" << stroke
        << "\" stroke-width=\"1.5\"/>\n";
    }
  }
  // Legend.
  double ly = T + 10;
  const double lx = W - R + 15;
  auto legend = [&](const std::string& mark, const std::string& text) {
    s << mark << "<text x=\"" << lx + 14 << "\" y=\"" << ly + 4 << "\">" << text << "</text>\n";
    ly += 18;
  };
  for (Technique t : {Technique::ViewAligned, Technique::HalfAngle, Technique::AxisAligned}) {
    bool used = false;
    for (const Point* p : pts) used = used || p->technique == t;
    if (!used) continue;
    std::ostringstream m;
    m << "<circle cx=\"" << lx << "\" cy=\"" << ly << "\" r=\"4.5\" fill=\"" << colour(t) << "\"/>";
    legend(m.str(), technique_name(t));
  }
  std::ostringstream m1, m2, m3, m4;
  m1 << "<circle cx=\"" << lx << "\" cy=\"" << ly << "\" r=\"4.5\" fill=\"#888\"/>";
  legend(m1.str(), "16f buffers");
  m2 << "<circle cx=\"" << lx << "\" cy=\"" << ly << "\" r=\"4.5\" fill=\"white\" stroke=\"#888\" stroke-width=\"1.5\"/>";
  legend(m2.str(), "32f buffers");
  m3 << "<rect x=\"" << lx - 4.5 << "\" y=\"" << ly - 4.5 << "\" width=\"9\" height=\"9\" fill=\"#888\"/>";
  legend(m3.str(), "8-bit buffers");
  m4 << "<circle cx=\"" << lx << "\" cy=\"" << ly << "\" r=\"3\" fill=\"#888\"/>";
  legend(m4.str(), "light buffer < image");
  legend("<line x1=\"" + fmt(lx - 6) + "\" y1=\"" + fmt(ly) + "\" x2=\"" + fmt(lx + 6) + "\" y2=\"" + fmt(ly) +
             "\" stroke=\"#555\" stroke-width=\"2\"/>",
         "Pareto front");
  legend("", "(black rim: on it;");
  legend("", " labels: slices)");
  s << "</svg>\n";
  return s.str();
}

std::string file_stem(const std::string& name) {
  std::string out;
  for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '-';
  return out;
}

Result<SceneCase> load_case(const std::string& path, const BenchOptions& o) {
  SceneCase c;
  if (path.empty()) {
    VKVOL_ASSIGN(c.scene, parse_scene_json(kDefaultScene, "built-in bench scene", "."));
    c.name = "demo-cloud";
  } else {
    VKVOL_ASSIGN(c.scene, load_scene_file(path));
    c.name = fs::path(path).stem().string();
  }
  if (o.volume) c.scene.volume = *o.volume;
  c.volume_spec = c.scene.volume;
  VKVOL_ASSIGN(c.volume, load_volume(c.scene.volume, c.scene.load));
  if (c.scene.transfer_function) {
    c.tf = *c.scene.transfer_function;
  } else {
    const glm::dvec3 sp = c.volume.spacing();
    c.tf = TransferFunction::default_for(c.volume.value_min(), c.volume.value_max(), std::min({sp.x, sp.y, sp.z}));
  }
  VKVOL_TRY(c.tf.validate());
  c.lights = c.scene.lights;
  if (c.lights.empty()) c.lights.push_back(Light{});
  c.lights.resize(1);  // half-angle takes one light
  return c;
}

}  // namespace

std::string bench_help_text() {
  return "vkvol bench [SCENE.json ...] [options]\n"
         "  Speed against error: for every point of a sweep over technique x slices x precision x light-buffer\n"
         "  size, times frames (GPU timestamps, per pass, host clock) and measures the error against a converged\n"
         "  CPU reference (cached). Writes bench.csv, bench.json, bench.md and one SVG plot per scene to --out;\n"
         "  columns in docs/PERFORMANCE.md. Progress on stderr.\n"
         "  SCENE.json              scenes to sweep [default: the demo cloud at 256^3, as scenes/demo.json]\n"
         "  --sweep AXIS=LIST       one axis of the sweep; repeatable. Axes and defaults:\n"
         "                            technique=view-aligned,half-angle\n"
         "                            slices=64,128,256,512   (--quick: 64,256; up to 16384)\n"
         "                            precision=16f,32f,8             (--quick: 16f)\n"
         "                            light-buffer=1,0.5  fraction of the image side (half-angle only)\n"
         "  --quick                 the short sweep above and 2 timed frames [default: off]\n"
         "  --volume FILE|demo:NAME replaces every scene's volume [default: the scene's]\n"
         "  --size WxH              timed image size [default: the scene's]\n"
         "  --error-size WxH        image size of the error measurement; the GPU renders the same settings at\n"
         "                          this size, light buffer scaled alike [default: 128x128]\n"
         "  --frames N              timed frames per point [default: 3, --quick: 2]\n"
         "  --warmup N              untimed frames first [default: 2]\n"
         "  --reference FILE.exr    compare with this image instead of the CPU reference (its size is the error\n"
         "                          size) [default: none]\n"
         "  --reference-step D      CPU reference step (world) [default: 0 (a quarter of the smallest voxel)]\n"
         "  --cache DIR             reference images, by a hash of scene and reference settings\n"
         "                          [default: out/bench-cache]\n"
         "  --out DIR               outputs [default: out/bench]\n"
         "  --ablate LIST           measure every point also without each named optimisation, frames\n"
         "                          interleaved: tight (tight box and bricks), bricks (brick skipping),\n"
         "                          termination (early ray termination), replay (command-buffer replay),\n"
         "                          prune (render-plan pruning), plan (all of them off: \"unplanned\")\n"
         "                          [default: none]\n"
         "  --error-targets LIST    per target (relative RMSE, e.g. 0.05,0.02,0.01) and technique, the settings\n"
         "                          vkvol render --error would choose, timed and measured like a sweep point;\n"
         "                          replaces the slices, precision and light-buffer axes [default: none]\n"
         "  --no-ceiling            skip the throughput-ceiling probe [default: off]\n"
         "  --device NAME|INDEX     Vulkan device [default: $VKVOL_DEVICE, else discrete > integrated > cpu]\n";
}

int run_bench(const std::vector<std::string>& args) {
  auto parsed = parse(args);
  if (!parsed.ok()) return fail(parsed.error().message, kExitUsage);
  BenchOptions o = std::move(parsed).value();
  if (o.help) {
    std::cout << bench_help_text();
    return kExitOk;
  }
  const std::vector<Technique> techniques = o.techniques.value_or(std::vector{Technique::ViewAligned, Technique::HalfAngle});
  const std::vector<int> slice_counts =
      o.slices.value_or(o.quick ? std::vector<int>{64, 256} : std::vector<int>{64, 128, 256, 512});
  const std::vector<Precision> precisions = o.precisions.value_or(
      o.quick ? std::vector{Precision::Float16} : std::vector{Precision::Float16, Precision::Float32, Precision::Unorm8});
  const std::vector<double> light_scales = o.light_scales.value_or(std::vector<double>{1.0, 0.5});
  const int frames = o.frames.value_or(o.quick ? 2 : 3);

  std::optional<Image> external_reference;
  if (!o.reference_path.empty()) {
    auto img = read_exr(o.reference_path);
    if (!img.ok()) return fail(img.error().message, kExitFailure);
    external_reference = std::move(img).value();
    o.error_size = {external_reference->width, external_reference->height};
  }

  std::vector<SceneCase> cases;
  if (o.scenes.empty()) o.scenes.emplace_back();
  for (const std::string& path : o.scenes) {
    auto c = load_case(path, o);
    if (!c.ok()) return fail(c.error().message, kExitFailure);
    cases.push_back(std::move(c).value());
  }

  EngineOptions engine_options;
  engine_options.device = o.device;
  auto engine = Engine::create(engine_options);
  if (!engine.ok()) return fail(engine.error().message, kExitFailure);
  const std::string device = engine->device().name, cpu = cpu_name();

  // The points, and the work each costs (∝ slices, two passes for half-angle), for the estimate.
  std::vector<Point> points;
  double total_work = 0.0;
  std::vector<std::pair<std::string, EngineTuning>> variants = {{"planned", EngineTuning{}}};
  for (const std::string& a : o.ablations) {
    EngineTuning t;
    if (a == "tight" || a == "plan") t.tight_bounds = t.brick_skipping = false;
    if (a == "bricks" || a == "plan") t.brick_skipping = false;
    if (a == "termination" || a == "plan") t.early_termination = false;
    if (a == "replay" || a == "plan") t.replay = false;
    if (a == "prune" || a == "plan") t.prune = false;
    variants.emplace_back(a == "plan" ? "unplanned" : a == "termination" ? "no ET" : "no " + a, t);
  }
  for (const SceneCase& c : cases) {
    const glm::ivec2 sz = o.size.value_or(glm::ivec2(c.scene.render.width, c.scene.render.height));
    if (!o.error_targets.empty()) {
      for (Technique t : techniques)
        for (double target : o.error_targets)
          for (const auto& [variant, tuning] : variants) {
            Point p;
            p.scene = c.name;
            p.technique = t;
            p.width = sz.x, p.height = sz.y, p.variant = variant, p.tuning = tuning, p.error_target = target;
            points.push_back(p);
            total_work += 256.0 * (lit(t) ? 2.0 : 1.0) * (frames + o.warmup + 2);  // slices unknown until chosen
          }
      continue;
    }
    for (Technique t : techniques)
      for (int n : slice_counts)
        for (Precision pr : precisions)
          for (double ls : lit(t) ? light_scales : std::vector<double>{0.0})
            for (const auto& [variant, tuning] : variants) {
              Point p;
              p.scene = c.name;
              p.technique = t;
              p.width = sz.x, p.height = sz.y, p.slices = n, p.precision = pr, p.light_scale = ls;
              p.variant = variant, p.tuning = tuning;
              if (ls > 0) p.light_w = std::max(1, int(std::lround(sz.x * ls))), p.light_h = std::max(1, int(std::lround(sz.y * ls)));
              points.push_back(p);
              total_work += double(n) * (lit(t) ? 2.0 : 1.0) * (frames + o.warmup + 2);
            }
  }
  std::cerr << "vkvol bench: " << points.size() << " points on " << device << " (" << cpu << "), " << frames
            << " timed frames each\n";

  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) return fail("could not create '" + o.out_dir + "': " + ec.message(), kExitFailure);
  if (!external_reference) {
    fs::create_directories(o.cache_dir, ec);
    if (ec) return fail("could not create '" + o.cache_dir + "': " + ec.message(), kExitFailure);
  }

  ReferenceOptions ref_options;
  ref_options.step_world = o.reference_step;
  std::size_t next = 0;
  double done_work = 0.0;
  Progress progress(total_work);
  for (SceneCase& c : cases) {
    if (auto r = engine->set_volume(c.volume); !r.ok()) return fail(r.error().message, kExitFailure);
    const Box box = c.volume.bounds();
    RenderSettings base = c.scene.render;
    base.sample_distance_world = 0.0;
    const glm::ivec2 sz = o.size.value_or(glm::ivec2(base.width, base.height));
    const Camera camera = c.scene.camera.resolve(box, double(sz.x) / sz.y);
    const Camera error_camera = c.scene.camera.resolve(box, double(o.error_size.x) / o.error_size.y);

    // Throughput ceiling: view-aligned slices at the image size, 256 of them.
    if (!o.no_ceiling) {
      progress.update(done_work, c.name + ": throughput ceiling");
      RenderSettings s = base;
      s.width = sz.x, s.height = sz.y, s.slices = 256;
      for (ProbeShader shader : {ProbeShader::Trivial, ProbeShader::VolumeFetch}) {
        std::vector<double> rates;
        for (int f = 0; f < o.warmup + frames; ++f) {
          auto st = engine->render_probe(shader, camera, s);
          if (!st.ok()) return fail(st.error().message, kExitFailure);
          if (f >= o.warmup && st->gpu_ms > 0) rates.push_back(st->fragments / (st->gpu_ms * 1e-3));
        }
        const double rate = rates.empty() ? 0.0 : summarize(rates).med;
        (shader == ProbeShader::Trivial ? c.ceiling_trivial : c.ceiling_fetch) = rate;
      }
    }

    // References, one per optical model, cached on disk.
    std::map<int, Image> references;
    for (Technique t : techniques) {
      if (references.count(reference_model(t))) continue;
      if (external_reference) {
        references[reference_model(t)] = *external_reference;
        continue;
      }
      RenderSettings s = base;
      s.technique = t;
      s.width = o.error_size.x, s.height = o.error_size.y;
      const fs::path file = fs::path(o.cache_dir) / ("ref-" + reference_key(c, error_camera, s, ref_options) + ".exr");
      if (fs::exists(file)) {
        auto img = read_exr(file.string());
        if (img.ok() && img->width == s.width && img->height == s.height) {
          references[reference_model(t)] = std::move(img).value();
          continue;
        }
      }
      progress.update(done_work, c.name + ": CPU reference (" + (reference_model(t) == 2 ? "translucency" : lit(t) ? "single scattering" : "emission-absorption") +
                                     "), cached afterwards");
      auto img = render_reference(c.volume, c.tf, error_camera, c.lights, s, ref_options);
      if (!img.ok()) return fail(img.error().message, kExitFailure);
      if (auto w = write_image(file.string(), *img, ExrPixelType::Float); !w.ok())
        return fail(w.error().message, kExitFailure);
      references[reference_model(t)] = std::move(img).value();
    }

    for (; next < points.size() && points[next].scene == c.name; next += variants.size()) {
      Point* group = &points[next];
      const std::size_t nv = variants.size();
      if (group->error_target > 0) {
        RenderSettings s = base;
        s.technique = group->technique;
        s.width = sz.x, s.height = sz.y;
        progress.update(done_work, c.name + ": " + technique_name(group->technique) + " calibrating for --error " +
                                       fmt(group->error_target));
        engine->set_tuning(EngineTuning{});  // one choice for every variant, made with the engine as shipped
        auto choice = choose_for_error(*engine, c.volume, c.tf, camera, c.lights, s, group->error_target);
        if (!choice.ok()) return fail(choice.error().message, kExitFailure);
        for (std::size_t v = 0; v < nv; ++v) {
          Point& p = group[v];
          p.slices = choice->settings.slices, p.precision = choice->settings.precision;
          p.light_w = choice->settings.light_buffer_width, p.light_h = choice->settings.light_buffer_height;
          p.light_scale = p.light_w > 0 ? double(p.light_w) / sz.x : 0.0;
          p.predicted_error = choice->predicted_error, p.calibration_ms = choice->calibration_ms;
        }
      }
      auto settings_for = [&](const Point& p, glm::ivec2 image) {
        RenderSettings s = base;
        s.technique = p.technique;
        s.slices = p.slices;
        s.precision = p.precision;
        s.width = image.x, s.height = image.y;
        s.light_buffer_width = p.light_scale > 0 ? std::max(1, int(std::lround(image.x * p.light_scale))) : 0;
        s.light_buffer_height = p.light_scale > 0 ? std::max(1, int(std::lround(image.y * p.light_scale))) : 0;
        // A chosen light buffer keeps its size at the error size too: its floor is what it was chosen for.
        if (p.error_target > 0) s.light_buffer_width = p.light_w, s.light_buffer_height = p.light_h;
        return s;
      };
      const std::string what = c.name + ": " + technique_name(group->technique) + " " + std::to_string(group->slices) +
                               " slices " + precision_name(group->precision) +
                               (group->light_scale > 0 ? " light " + fmt(group->light_scale) : "");
      progress.update(done_work, what);

      // Timed frames, variants interleaved frame by frame so drift hits them alike. Interleaving
      // changes the inputs every frame, so a variant that replays renders three frames in a row
      // and times the third (the first that replays), as a steady camera would.
      std::vector<std::vector<double>> gpu(nv), host(nv);
      for (int f = 0; f < o.warmup + frames; ++f) {
        for (std::size_t v = 0; v < nv; ++v) {
          Point& p = group[v];
          engine->set_tuning(p.tuning);
          RenderStats st;
          const int repeats = nv > 1 && p.tuning.replay ? 3 : 1;
          for (int r = 0; r < repeats; ++r) {
            auto img = engine->render(c.tf, camera, c.lights, settings_for(p, sz), &st);
            if (!img.ok()) return fail(img.error().message, kExitFailure);
          }
          if (f < o.warmup) continue;
          p.replayed = st.replayed;
          gpu[v].push_back(st.gpu_ms);
          host[v].push_back(st.host_ms);
          p.slices_drawn = st.slices;
          p.fragments = st.fragments;
          p.device_bytes = st.device_bytes;
          p.drawn_box_fraction = st.drawn_box_fraction;
        }
      }
      for (std::size_t v = 0; v < nv; ++v) {
        Point& p = group[v];
        p.frames = frames;
        const Stat g = summarize(gpu[v]), h = summarize(host[v]);
        p.gpu_med = g.med, p.gpu_min = g.min, p.gpu_max = g.max;
        p.host_med = h.med, p.host_min = h.min, p.host_max = h.max;
        if (p.gpu_med > 0) p.fragments_per_s = p.fragments / (p.gpu_med * 1e-3);
        if (c.ceiling_trivial > 0) p.ceiling_fraction = p.fragments_per_s / c.ceiling_trivial;
        if (c.ceiling_fetch > 0) p.fetch_fraction = p.fragments_per_s / c.ceiling_fetch;

        // Per-pass split: one frame with timestamps around every pass.
        EngineTuning timed_tuning = p.tuning;
        timed_tuning.pass_timing = true;
        engine->set_tuning(timed_tuning);
        RenderStats st;
        auto timed = engine->render(c.tf, camera, c.lights, settings_for(p, sz), &st);
        if (!timed.ok()) return fail(timed.error().message, kExitFailure);
        p.eye_ms = st.gpu_eye_ms, p.light_ms = st.gpu_light_ms;
        p.other_ms = std::max(0.0, st.gpu_ms - st.gpu_eye_ms - st.gpu_light_ms);

        // Error at the error size, same settings.
        engine->set_tuning(p.tuning);
        auto small = engine->render(c.tf, error_camera, c.lights, settings_for(p, o.error_size));
        if (!small.ok()) return fail(small.error().message, kExitFailure);
        const ImageError e = compare_images(*small, references[reference_model(p.technique)]);
        p.rel_rmse = e.relative_rmse, p.psnr = e.psnr_db;
        std::copy(std::begin(e.max_abs), std::end(e.max_abs), p.max_abs);
        done_work += double(p.slices) * (lit(p.technique) ? 2.0 : 1.0) * (frames + o.warmup + 2);
      }
      progress.update(done_work, what);
    }
  }
  progress.finish();
  engine->set_tuning(EngineTuning{});

  mark_pareto(points);
  const fs::path out(o.out_dir);
  const std::string md = markdown_text(points, cases, device, cpu);
  Result<void> written = write_text(out / "bench.csv", csv_text(points));
  if (written.ok()) written = write_text(out / "bench.json", json_text(points, cases, device, cpu));
  if (written.ok()) written = write_text(out / "bench.md", md);
  std::vector<std::string> plots;
  for (const SceneCase& c : cases) {
    if (!written.ok()) break;
    const fs::path svg = out / ("bench-" + file_stem(c.name) + ".svg");
    written = write_text(svg, svg_text(points, c.name, c.volume_spec + " on " + device));
    plots.push_back(svg.string());
  }
  if (!written.ok()) return fail(written.error().message, kExitFailure);
  std::cout << md;
  std::cout << "wrote " << (out / "bench.csv").string() << ", bench.json, bench.md";
  for (const std::string& p : plots) std::cout << ", " << fs::path(p).filename().string();
  std::cout << " in " << o.out_dir << " (" << fmt(progress.seconds(), 3) << " s)\n";
  return kExitOk;
}

}  // namespace vkvol::cli
