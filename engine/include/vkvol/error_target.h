// Error targets: the slice count, buffer precision and light-buffer size that keep a render's
// error against the converged reference under a target, chosen from a few small calibration
// renders (docs/PERFORMANCE.md, "Error targets").
//
//   auto choice = vkvol::choose_for_error(engine, volume, tf, camera, lights, settings, 0.01);
//   auto image = engine.render(tf, camera, lights, choice->settings);
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "vkvol/camera.h"
#include "vkvol/engine.h"
#include "vkvol/light.h"
#include "vkvol/render_settings.h"
#include "vkvol/result.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol {

struct ErrorTargetOptions {
  // The choice keeps its predicted error under target / safety, for what the model misses (the
  // reference's own error, a calibration image smaller than the final one).
  double safety = 1.5;
  int calibration_width = 96;  // calibration image width at most; the aspect is kept
  int max_light_buffer = 2048;  // the light buffer may be raised up to this side
  // Check the chosen count at the full image size when calibration ran smaller (see below).
  bool full_size_check = true;
  // Called before each calibration render with what it measures (progress lines).
  std::function<void(const std::string&)> on_progress;
};

// One calibration render and what it was compared with.
struct CalibrationRender {
  int slices = 0;
  Precision precision = Precision::Float32;
  int light_buffer_width = 0, light_buffer_height = 0;  // 0: no light buffer
  double host_ms = 0.0;
};

// Slice-error estimate at one calibration count: ||I_n − I_2n|| / (1 − 2^−p), relative to the
// finest image's RMS.
struct SliceErrorEstimate {
  int slices = 0;
  double difference = 0.0;  // relative RMSE between the images at `slices` and 2·`slices`
  double order = 0.0;       // p fitted from neighbouring differences, clamped to [0.5, 3]
  double error = 0.0;       // predicted relative RMSE at `slices` against the converged image
};

struct ErrorTargetChoice {
  RenderSettings settings;  // the base settings with slices, precision and light buffer chosen
  double target = 0.0;
  // Relative RMSE predicted against the reference: the sum of the three terms below.
  double predicted_error = 0.0;
  double slice_error = 0.0;      // slicing (32F), from the Richardson fit
  double light_error = 0.0;      // light-buffer resolution (lit techniques), at the chosen size
  double precision_error = 0.0;  // 16F against 32F at the chosen count; 0 for 32F
  double light_order = 0.0;      // fitted order of the light-buffer error (0: not lit)
  // The slicing error at the chosen count measured at the full image size and predicted from the
  // calibration image (0 both: the calibration image was the full size); slice_error is the
  // larger of the two.
  double full_size_slice_error = 0.0, calibration_slice_error = 0.0;
  bool reachable = true;         // false: predicted_error > target even at the caps
  std::string warning;           // why not reachable; empty when it is
  std::vector<SliceErrorEstimate> slice_estimates;
  std::vector<CalibrationRender> calibration;
  double calibration_ms = 0.0;
};

// Chooses settings for `target` (relative RMSE in (0, 1)). `engine` must hold `volume` (its
// sampling rate places the first calibration counts) and its current tuning is used. Starting at
// about a quarter of the voxels along the view, calibration renders at doubling slice counts in
// 32F estimate the slicing error by Richardson differences; for lit techniques the light buffer
// at half, the requested and twice the requested size gives its floor, and the buffer is raised
// (up to `max_light_buffer`) when that floor takes more than half the budget; 16F is chosen when
// its measured difference from 32F at the chosen count is under a quarter of the target and fits
// the budget, else 32F; 8-bit never. When the calibration image is smaller than the final one, the
// chosen count is checked at the full size against twice its slices and doubled while that error
// overruns the slice budget (what a small image averages away: thin structures at low counts). An
// unreachable target is not an error: the best settings come back with reachable = false and a
// warning.
Result<ErrorTargetChoice> choose_for_error(Engine& engine, const Volume& volume, const TransferFunction& tf,
                                           const Camera& camera, std::span<const Light> lights,
                                           const RenderSettings& base, double target,
                                           const ErrorTargetOptions& options = {});

// One line for logs and the CLI: "96 slices, 16f, light buffer 512x512, predicted error 0.71% …".
std::string describe(const ErrorTargetChoice& choice);

}  // namespace vkvol
