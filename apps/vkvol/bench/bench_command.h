// `vkvol bench`: speed against error. Sweeps technique × slice count × buffer precision ×
// light-buffer size over one or more scenes; per point it times frames (GPU timestamps, per pass,
// and the host clock), measures the error against a converged CPU reference (cached on disk), and
// writes CSV, JSON, a Markdown table and an SVG speed-vs-error plot with the Pareto front. It also
// measures the device's fragment-throughput ceiling. Columns: docs/PERFORMANCE.md.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flags.h"
#include "vkvol/reference.h"
#include "vkvol/render_settings.h"

namespace vkvol::cli {

struct BenchOptions {
  bool quick = false, no_ceiling = false;
  bool no_reference_check = false;  // --no-reference-check: skip refining each CPU reference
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
  std::string reference_path;   // --reference FILE.exr, or "ms": multiple scattering for the lit techniques
  int ms_samples = 1024;        // --ms-samples: the path tracer's paths per pixel
  bool multiple_scattering() const { return reference_path == "ms"; }
  double reference_step = 0.0;  // 0: the reference's default
  int reference_light_rays = ReferenceOptions{}.light_rays;
  std::string out_dir = "out/bench", cache_dir = "out/bench-cache";
  // --ablate: each names an optimisation measured also without it (variant "no …"); "plan"
  // measures the engine with every one off ("unplanned").
  std::vector<std::string> ablations;
  std::string device;
  // --error-targets: per target, the settings choose_for_error picks replace the slices,
  // precision and light-buffer axes.
  std::vector<double> error_targets;
};

Command bench_command(BenchOptions& options);
// A CPU reference is trusted for errors at least this many times what refining it changes it by.
inline constexpr double kReferenceCheckFactor = 4.0;
// `args` are the words after "bench". Progress on stderr, the table on stdout.
int run_bench(std::span<const std::string> args);

}  // namespace vkvol::cli
