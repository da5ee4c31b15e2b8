// The flag table of `vkvol bench`.
#include <algorithm>

#include "bench/bench_command.h"

namespace vkvol::cli {
namespace {

constexpr std::string_view kAblations[] = {"tight", "bricks", "termination", "replay", "prune", "plan"};

// One axis of the sweep from its list: "slices=64,128", "precision=16f,8", ...
Result<void> parse_axis(std::string_view axis, std::string_view list, BenchOptions& o) {
  const std::string flag = "--sweep " + std::string(axis);
  if (axis == "technique") {
    std::vector<Technique> v;
    for (auto w : value::split(list)) {
      auto t = parse_technique(w);
      if (!t.ok()) return value::usage(flag + ": " + t.error().message);
      v.push_back(*t);
    }
    o.techniques = v;
  } else if (axis == "slices") {
    VKVOL_ASSIGN(const std::vector<std::int64_t> counts, value::integers(flag, list, 0, 1, RenderSettings::kMaxSlices));
    o.slices = std::vector<int>(counts.begin(), counts.end());
  } else if (axis == "precision") {
    std::vector<Precision> v;
    for (auto w : value::split(list)) {
      auto p = parse_precision(w);
      if (!p.ok()) return value::usage(flag + ": " + p.error().message);
      v.push_back(*p);
    }
    o.precisions = v;
  } else if (axis == "light-buffer") {
    VKVOL_ASSIGN(const std::vector<double> v, value::numbers(flag, list, 0));
    for (double s : v)
      if (!(s > 0.0 && s <= 4.0))
        return value::usage(flag + ": a fraction of the image size in (0, 4], got '" + format_number(s) + "'");
    o.light_scales = v;
  } else {
    return value::usage("--sweep: unknown axis '" + std::string(axis) + "' (technique, slices, precision, light-buffer)");
  }
  return {};
}

}  // namespace

Command bench_command(BenchOptions& o) {
  Command c{"bench", "vkvol bench [SCENE.json ...] [options]",
      "Speed against error over a sweep of settings. For every point of a sweep over technique x slices x "
      "precision x light-buffer size, times frames (GPU timestamps, per pass, host clock) and measures the error "
      "against a converged CPU reference (cached). Writes bench.csv, bench.json, bench.md and one SVG plot per "
      "scene to --out; columns in docs/PERFORMANCE.md. Progress on stderr. Scenes default to the demo cloud at "
      "256^3, as scenes/demo.json."};
  c.max_operands = -1;
  c.groups.push_back(
      {"",
       {
           {"--sweep", "AXIS=LIST",
            "one axis of the sweep; repeatable. Axes: technique (view-aligned,half-angle), slices (64,128,256,512; "
            "--quick: 64,256; up to 16384), precision (16f,32f,8; --quick: 16f), light-buffer (1,0.5: a fraction of "
            "the image side, lit techniques only)",
            "the lists given",
            [&o](std::string_view v) -> Result<void> {
              const std::size_t eq = v.find('=');
              if (eq == std::string_view::npos) return value::usage("--sweep: expected AXIS=LIST, got '" + std::string(v) + "'");
              return parse_axis(v.substr(0, eq), v.substr(eq + 1), o);
            }},
           flag::on("--quick", "the short sweep above and 2 timed frames", o.quick),
           flag::text("--volume", "FILE|demo:NAME", "replaces every scene's volume", "the scene's", o.volume),
           flag::size("--size", "timed image size", "the scene's", o.size),
           flag::size("--error-size",
                      "image size of the error measurement; the GPU renders the same settings at this size, light "
                      "buffer scaled alike",
                      format_size(o.error_size), o.error_size),
           {"--frames", "N", "timed frames per point", "3, --quick: 2",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--frames", v, 1, 1000));
              o.frames = int(n);
              return {};
            }},
           {"--warmup", "N", "untimed frames first", std::to_string(o.warmup),
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--warmup", v, 0, 100));
              o.warmup = int(n);
              return {};
            }},
           flag::text("--reference", "FILE.exr|ms",
                      "compare with this image instead of the CPU reference (its size is the error size); ms: the "
                      "lit techniques (half-angle, translucent) against multiple scattering, path traced on the CPU "
                      "(cached), their error over RGB",
                      "none", o.reference_path),
           {"--ms-samples", "N", "with --reference ms: paths per pixel of the multiple-scattering reference",
            std::to_string(o.ms_samples),
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(const std::int64_t n, value::integer("--ms-samples", v, 2, 1 << 20));
              o.ms_samples = int(n);
              return {};
            }},
           flag::reference_step("CPU reference step, world units", "0 (a quarter of the smallest voxel)",
                                o.reference_step),
           flag::reference_light_rays(o.reference_light_rays),
           flag::text("--cache", "DIR", "reference images, by a hash of scene and reference settings", o.cache_dir,
                      o.cache_dir),
           flag::text("--out", "DIR", "outputs", o.out_dir, o.out_dir),
           {"--ablate", "LIST",
            "measure every point also without each named optimisation, frames interleaved: tight (tight box and "
            "bricks), bricks (brick skipping), termination (early ray termination), replay (command-buffer replay), "
            "prune (render-plan pruning), plan (all of them off: \"unplanned\")",
            "none",
            [&o](std::string_view v) -> Result<void> {
              for (auto w : value::split(v)) {
                if (std::find(std::begin(kAblations), std::end(kAblations), w) == std::end(kAblations))
                  return value::usage("--ablate: expected tight, bricks, termination, replay, prune or plan, got '" +
                                      std::string(w) + "'");
                if (std::find(o.ablations.begin(), o.ablations.end(), w) == o.ablations.end()) o.ablations.emplace_back(w);
              }
              return {};
            }},
           {"--error-targets", "LIST",
            "per target (relative RMSE, e.g. 0.05,0.02,0.01) and technique, the settings vkvol render --error would "
            "choose, timed like a sweep point and its error measured at the timed size, where --error promises it "
            "(a CPU reference at that size, cached); replaces the slices, precision and light-buffer axes",
            "none",
            [&o](std::string_view v) -> Result<void> {
              VKVOL_ASSIGN(o.error_targets, value::numbers("--error-targets", v, 0));
              for (double t : o.error_targets)
                if (!(t > 0.0 && t < 1.0))
                  return value::usage("--error-targets: each a relative RMSE in (0, 1), got '" + format_number(t) + "'");
              return {};
            }},
           flag::on("--no-ceiling", "skip the throughput-ceiling probe", o.no_ceiling),
           flag::on("--no-reference-check",
                    "skip the reference check: by default each CPU reference is rendered again with its steps "
                    "halved and light rays doubled (cached alike), and bench.md says whether every error it judges "
                    "is at least " + format_number(kReferenceCheckFactor) + " times what that changed",
                    o.no_reference_check),
           flag::device(o.device),
       }});
  return c;
}

}  // namespace vkvol::cli
