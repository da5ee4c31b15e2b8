// The bench's sweep: the scenes, the points of the sweep and their measurements.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bench/bench_command.h"
#include "vkvol/diagnostics.h"
#include "vkvol/engine.h"
#include "vkvol/scene.h"

namespace vkvol::cli {

struct SceneCase {
  std::string name, volume_spec;
  Scene scene;
  Volume volume;
  TransferFunction tf;
  std::vector<Light> lights;
  double ceiling_trivial = 0.0, ceiling_fetch = 0.0;  // fragments per second
};

// One point of the sweep: what it renders and what was measured.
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
  int error_width = 0, error_height = 0;  // the image the error was measured on
  // What the error is against: "cpu" (the CPU reference of the technique's model), "ms" (multiple
  // scattering, path traced; error over RGB) or "file" (--reference FILE), and the estimated
  // relative noise of that reference (the path tracer's; 0 for the others).
  std::string reference = "cpu";
  double reference_noise = 0;
  // "cpu": the relative RMSE between the reference and one with its steps halved and light rays
  // doubled (ReferenceOptions::refinement; 0 with --no-reference-check).
  double reference_change = 0;
};

// The reference's optical model: emission–absorption (view- and axis-aligned), single scattering
// (half-angle) or translucency; techniques sharing a model share reference images.
int reference_model(Technique t);
// The CPU reference's optical model by name, as progress and bench.md say it.
const char* reference_model_name(Technique t);
bool lit(Technique t);

Result<SceneCase> load_case(const std::string& path, const BenchOptions& o);

// The variants `--ablate` asks for, "planned" first.
std::vector<std::pair<std::string, EngineTuning>> variants(const BenchOptions& o);

// Renders and measures every point; points are grouped by scene, then by variant.
struct SweepPlan {
  std::vector<Point> points;
  double total_work = 0.0;  // for the progress estimate, ∝ slices and passes
};
SweepPlan plan_sweep(const std::vector<SceneCase>& cases, const BenchOptions& o, int frames);
Result<void> run_sweep(Engine& engine, std::vector<SceneCase>& cases, SweepPlan& plan, const BenchOptions& o,
                       int frames, double& seconds);

// Marks, per scene, technique and variant, the points no other point beats in both time and error.
void mark_pareto(std::vector<Point>& points);

}  // namespace vkvol::cli
