#include "bench/sweep.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "measures.h"
#include "progress.h"
#include "bench/reference_cache.h"
#include "vkvol/error_target.h"
#include "vkvol/image.h"
#include "vkvol/volume_io.h"

namespace vkvol::cli {
namespace {

namespace fs = std::filesystem;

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

struct Stat {
  double med, min, max;
};
Stat summarize(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  const double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return {med, v.front(), v.back()};
}

double work_of(int slices, Technique t, int frames, int warmup) {
  return double(slices) * (lit(t) ? 2.0 : 1.0) * (frames + warmup + 2);
}

}  // namespace

int reference_model(Technique t) { return t == Technique::HalfAngle ? 1 : t == Technique::Translucent ? 2 : 0; }
bool lit(Technique t) { return reference_model(t) != 0; }
const char* reference_model_name(Technique t) {
  const int model = reference_model(t);
  return model == 2 ? "translucency" : model == 1 ? "single scattering" : "emission-absorption";
}

namespace {
// The model a point's error is measured against: its own, or with --reference ms multiple
// scattering for both lit techniques.
constexpr int kMultipleScattering = 3;
int error_model(Technique t, const BenchOptions& o) {
  return o.multiple_scattering() && lit(t) ? kMultipleScattering : reference_model(t);
}
}  // namespace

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
  VKVOL_ASSIGN(const ResolvedScene resolved, resolve_scene(c.scene, c.volume));
  c.tf = resolved.tf;
  c.scene.render = resolved.settings;  // a voxel crop in world units
  c.scene.crop_voxels.reset();
  // Every lit point of the sweep needs one light, whatever technique the scene names.
  c.lights = resolved.lights.empty() ? std::vector<Light>{camera_key_light()} : resolved.lights;
  c.lights.resize(1);
  return c;
}

std::vector<std::pair<std::string, EngineTuning>> variants(const BenchOptions& o) {
  std::vector<std::pair<std::string, EngineTuning>> out = {{"planned", EngineTuning{}}};
  for (const std::string& a : o.ablations) {
    EngineTuning t;
    if (a == "tight" || a == "plan") t.tight_bounds = t.brick_skipping = false;
    if (a == "bricks" || a == "plan") t.brick_skipping = false;
    if (a == "termination" || a == "plan") t.early_termination = false;
    if (a == "replay" || a == "plan") t.replay = false;
    if (a == "prune" || a == "plan") t.prune = false;
    out.emplace_back(a == "plan" ? "unplanned" : a == "termination" ? "no ET" : "no " + a, t);
  }
  return out;
}

SweepPlan plan_sweep(const std::vector<SceneCase>& cases, const BenchOptions& o, int frames) {
  const std::vector<Technique> techniques = o.techniques.value_or(std::vector{Technique::ViewAligned, Technique::HalfAngle});
  const std::vector<int> slice_counts =
      o.slices.value_or(o.quick ? std::vector<int>{64, 256} : std::vector<int>{64, 128, 256, 512});
  const std::vector<Precision> precisions = o.precisions.value_or(
      o.quick ? std::vector{Precision::Float16} : std::vector{Precision::Float16, Precision::Float32, Precision::Unorm8});
  const std::vector<double> light_scales = o.light_scales.value_or(std::vector<double>{1.0, 0.5});
  const auto vs = variants(o);
  SweepPlan plan;
  for (const SceneCase& c : cases) {
    const glm::ivec2 sz = o.size.value_or(glm::ivec2(c.scene.render.width, c.scene.render.height));
    auto add = [&](Point p) {
      for (const auto& [variant, tuning] : vs) {
        p.variant = variant, p.tuning = tuning;
        plan.points.push_back(p);
        // The slice count of an error target is unknown until chosen; 256 stands in.
        plan.total_work += work_of(p.error_target > 0 ? 256 : p.slices, p.technique, frames, o.warmup);
      }
    };
    Point base;
    base.scene = c.name;
    base.width = sz.x, base.height = sz.y;
    if (!o.error_targets.empty()) {
      for (Technique t : techniques)
        for (double target : o.error_targets) {
          Point p = base;
          p.technique = t, p.error_target = target;
          add(p);
        }
      continue;
    }
    for (Technique t : techniques)
      for (int n : slice_counts)
        for (Precision pr : precisions)
          for (double ls : lit(t) ? light_scales : std::vector<double>{0.0}) {
            Point p = base;
            p.technique = t, p.slices = n, p.precision = pr, p.light_scale = ls;
            if (ls > 0)
              p.light_w = std::max(1, int(std::lround(sz.x * ls))), p.light_h = std::max(1, int(std::lround(sz.y * ls)));
            add(p);
          }
  }
  return plan;
}

namespace {

// The progress total counts the points' frames only: work outside it (the ceiling probe, the
// references) stays out of the estimate of the time left.
struct SetAside {
  explicit SetAside(Progress& p) : progress(p), started(p.seconds()) {}
  ~SetAside() { progress.set_aside(progress.seconds() - started); }
  Progress& progress;
  double started;
};

}  // namespace

Result<void> run_sweep(Engine& engine, std::vector<SceneCase>& cases, SweepPlan& plan, const BenchOptions& o,
                       int frames, double& seconds) {
  std::optional<Image> external_reference;
  glm::ivec2 error_size = o.error_size;
  if (!o.reference_path.empty() && !o.multiple_scattering()) {
    VKVOL_ASSIGN(external_reference, read_exr(o.reference_path));
    error_size = {external_reference->width, external_reference->height};
  }
  const ReferenceCache cache(o.cache_dir);
  ReferenceOptions ref_options;
  ref_options.step_world = o.reference_step;
  ref_options.light_rays = o.reference_light_rays;
  MultipleScatteringOptions ms_options;
  ms_options.samples_per_pixel = o.ms_samples;
  const std::size_t nv = variants(o).size();
  std::vector<Point>& points = plan.points;
  std::size_t next = 0;
  double done_work = 0.0;
  Progress progress("bench", plan.total_work, {.quiet = false, .delay_seconds = 0.0, .tty = -1, .line_per_step = true});
  for (SceneCase& c : cases) {
    VKVOL_TRY(engine.set_volume(c.volume));
    RenderSettings base = c.scene.render;
    base.sample_distance_world = 0.0;
    const glm::ivec2 sz = o.size.value_or(glm::ivec2(base.width, base.height));
    // Framed as `vkvol render` frames the scene, at both image sizes.
    auto camera_at = [&](glm::ivec2 size) -> Result<Camera> {
      Scene sized = c.scene;
      sized.render.width = size.x, sized.render.height = size.y;
      VKVOL_ASSIGN(const ResolvedScene r, resolve_scene(sized, c.volume));
      return r.camera;
    };
    VKVOL_ASSIGN(const Camera camera, camera_at(sz));
    VKVOL_ASSIGN(const Camera error_camera, camera_at(error_size));

    // Throughput ceiling: view-aligned slices at the image size, 256 of them.
    if (!o.no_ceiling) {
      const SetAside aside(progress);
      progress.update(done_work, c.name + ": throughput ceiling");
      RenderSettings s = base;
      s.width = sz.x, s.height = sz.y, s.slices = 256;
      for (ProbeShader shader : {ProbeShader::Trivial, ProbeShader::VolumeFetch}) {
        std::vector<double> rates;
        for (int f = 0; f < o.warmup + frames; ++f) {
          VKVOL_ASSIGN(const RenderStats st, render_probe(engine, shader, camera, s));
          if (f >= o.warmup && st.gpu_ms > 0) rates.push_back(st.fragments / (st.gpu_ms * 1e-3));
        }
        // The fastest frame, as for the points' fractions below: on a shared machine the least
        // disturbed one is the closest to what the device does.
        const double rate = rates.empty() ? 0.0 : summarize(rates).max;
        (shader == ProbeShader::Trivial ? c.ceiling_trivial : c.ceiling_fetch) = rate;
      }
    }

    // References, one per optical model, at the error size; error-target points are measured at
    // the timed size (what --error promises), against references of their own there.
    std::map<int, Image> references, timed_references;
    // The references' own errors, by model: the path tracer's noise estimate, or what refining
    // the CPU reference changes.
    std::map<int, double> own_error, timed_own_error;
    // One reference of `model` at `size`, from the cache or rendered (and cached), and its own error.
    auto reference_for = [&](Technique t, glm::ivec2 size, const Camera& cam, const std::string& what,
                             std::map<int, Image>& images, std::map<int, double>& own_errors) -> Result<void> {
      const SetAside aside(progress);
      const int model = error_model(t, o);
      RenderSettings s = base;
      s.technique = t;
      s.width = size.x, s.height = size.y;
      if (model == kMultipleScattering) {
        // Minutes of path tracing: say so every tenth of the rows.
        const std::string label =
            c.name + ": multiple scattering, " + std::to_string(o.ms_samples) + " paths per pixel" + what;
        MultipleScatteringOptions traced_options = ms_options;
        traced_options.on_progress = [&](int rows_done, int rows) {
          if (rows_done * 10 / rows != (rows_done - 1) * 10 / rows)
            progress.update(done_work, label + ", " + std::to_string(rows_done * 100 / rows) + " % of the rows");
        };
        VKVOL_ASSIGN(ReferenceCache::Traced traced,
                     cache.get_multiple_scattering(c, cam, s, traced_options,
                                                   [&] { progress.update(done_work, label + ", cached afterwards"); }));
        images[model] = std::move(traced.image);
        own_errors[model] = traced.relative_noise;
        return {};
      }
      const std::string name = reference_model_name(t);
      VKVOL_ASSIGN(images[model], cache.get(c, cam, s, ref_options, [&] {
                     progress.update(done_work, c.name + ": CPU reference (" + name + ")" + what + ", cached afterwards");
                   }));
      if (o.no_reference_check) return {};
      ReferenceOptions refined = ref_options;
      refined.refinement = 1;
      VKVOL_ASSIGN(const Image finer, cache.get(c, cam, s, refined, [&] {
                     progress.update(done_work, c.name + ": refined CPU reference (" + name + ", to check it)" +
                                                    what + ", cached afterwards");
                   }));
      own_errors[model] = compare_images(images[model], finer).relative_rmse;
      return {};
    };
    for (std::size_t i = next; i < points.size() && points[i].scene == c.name; ++i) {
      const Technique t = points[i].technique;
      if (external_reference) {
        references[reference_model(t)] = *external_reference;
        continue;
      }
      if (points[i].error_target > 0) {
        if (timed_references.count(error_model(t, o))) continue;
        // At the error size too, the cache hands over what a sweep point of this model rendered.
        VKVOL_TRY(reference_for(t, sz, camera, sz == error_size ? "" : " at the timed size, for --error-targets",
                                timed_references, timed_own_error));
      } else if (!references.count(error_model(t, o))) {
        VKVOL_TRY(reference_for(t, error_size, error_camera, "", references, own_error));
      }
    }

    for (; next < points.size() && points[next].scene == c.name; next += nv) {
      Point* group = &points[next];
      if (group->error_target > 0) {
        RenderSettings s = base;
        s.technique = group->technique;
        s.width = sz.x, s.height = sz.y;
        progress.update(done_work, c.name + ": " + to_string(group->technique) + " calibrating for --error " +
                                       format_number(group->error_target));
        set_tuning(engine, EngineTuning{});  // one choice for every variant, made with the engine as shipped
        VKVOL_ASSIGN(const ErrorTargetChoice choice,
                     choose_for_error(engine, c.volume, c.tf, camera, c.lights, s, group->error_target));
        for (std::size_t v = 0; v < nv; ++v) {
          Point& p = group[v];
          p.slices = choice.settings.slices, p.precision = choice.settings.precision;
          p.light_w = choice.settings.light_buffer_width, p.light_h = choice.settings.light_buffer_height;
          p.light_scale = p.light_w > 0 ? double(p.light_w) / sz.x : 0.0;
          p.predicted_error = choice.predicted_error, p.calibration_ms = choice.calibration_ms;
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
      const std::string what = c.name + ": " + to_string(group->technique) + " " + std::to_string(group->slices) +
                               " slices " + to_string(group->precision) +
                               (group->light_scale > 0 ? " light " + format_number(group->light_scale) : "");
      progress.update(done_work, what);

      // Timed frames, variants interleaved frame by frame so drift hits them alike. Interleaving
      // changes the inputs every frame, so a variant that replays renders three frames in a row
      // and times the third (the first that replays), as a steady camera would.
      std::vector<std::vector<double>> gpu(nv), host(nv);
      for (int f = 0; f < o.warmup + frames; ++f) {
        for (std::size_t v = 0; v < nv; ++v) {
          Point& p = group[v];
          set_tuning(engine, p.tuning);
          RenderStats st;
          const int repeats = nv > 1 && p.tuning.replay ? 3 : 1;
          for (int r = 0; r < repeats; ++r) VKVOL_TRY(engine.render(c.tf, camera, c.lights, settings_for(p, sz), &st));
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
        // Fractions of the ceilings from the fastest frames of both (the ceiling probe's too):
        // medians would compare two moments of other load on the machine.
        const double best_rate = p.gpu_min > 0 ? p.fragments / (p.gpu_min * 1e-3) : 0.0;
        if (c.ceiling_trivial > 0) p.ceiling_fraction = best_rate / c.ceiling_trivial;
        if (c.ceiling_fetch > 0) p.fetch_fraction = best_rate / c.ceiling_fetch;

        // Per-pass split: one frame with timestamps around every pass.
        EngineTuning timed_tuning = p.tuning;
        timed_tuning.pass_timing = true;
        set_tuning(engine, timed_tuning);
        RenderStats st;
        VKVOL_TRY(engine.render(c.tf, camera, c.lights, settings_for(p, sz), &st));
        p.eye_ms = st.gpu_eye_ms, p.light_ms = st.gpu_light_ms;
        p.other_ms = std::max(0.0, st.gpu_ms - st.gpu_eye_ms - st.gpu_light_ms);

        // Error at the error size, same settings; an error target's at the timed size.
        set_tuning(engine, p.tuning);
        const bool timed = p.error_target > 0 && !external_reference;
        const glm::ivec2 measured_size = timed ? sz : error_size;
        VKVOL_ASSIGN(const Image measured, engine.render(c.tf, timed ? camera : error_camera, c.lights,
                                                         settings_for(p, measured_size)));
        const int model = external_reference ? reference_model(p.technique) : error_model(p.technique, o);
        const Image& against = (timed ? timed_references : references)[model];
        const ImageError e = compare_images(measured, against);
        p.error_width = measured_size.x, p.error_height = measured_size.y;
        p.rel_rmse = e.relative_rmse, p.psnr = e.psnr_db;
        p.reference = external_reference ? "file" : model == kMultipleScattering ? "ms" : "cpu";
        const std::map<int, double>& own = timed ? timed_own_error : own_error;
        if (model == kMultipleScattering) {
          p.rel_rmse = relative_rmse_rgb(measured, against);
          p.reference_noise = own.at(model);
        } else if (!external_reference && own.count(model)) {
          p.reference_change = own.at(model);
        }
        std::copy(std::begin(e.max_abs), std::end(e.max_abs), p.max_abs);
        done_work += work_of(p.slices, p.technique, frames, o.warmup);
      }
      progress.update(done_work, what);
    }
  }
  progress.finish();
  set_tuning(engine, EngineTuning{});
  seconds = progress.seconds();
  return {};
}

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

}  // namespace vkvol::cli
