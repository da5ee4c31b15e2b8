#include "vkvol/error_target.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "plan/frame_plan.h"
#include "vkvol/image.h"

namespace vkvol {

namespace {

constexpr int kMinSlices = 4;
constexpr double kMinOrder = 0.5, kMaxOrder = 3.0;           // slicing: midpoint rule, ~2 measured
constexpr double kMinLightOrder = 0.5, kMaxLightOrder = 2.0;  // bilinear light lookup: ≤ 2
constexpr int kLightSlices = 128;        // slices of the light-floor renders, at most
constexpr int kLightMeasuredMax = 1024;  // light buffers measured up to this side; extrapolated beyond


int floor_pow2(double v) {
  int p = 1;
  while (p * 2 <= v) p *= 2;
  return p;
}

// Voxel planes a view ray crosses over the box's depth range: the depth range Σ|v_i|·size_i
// times the crossings per unit length Σ|v_i|/spacing_i.
double voxels_along_view(const Volume& volume, glm::dvec3 view_dir) {
  const glm::dvec3 v = glm::abs(glm::normalize(view_dir)), size = volume.bounds().size(), s = volume.spacing();
  return glm::dot(v, size) * (v.x / s.x + v.y / s.y + v.z / s.z);
}

double rms(const Image& image) { return compare_images(image, Image(image.width, image.height)).rmse; }

// The order p from two successive differences d_n = ||I_n − I_2n||, d_2n: d_n/d_2n = 2^p.
double fitted_order(double coarse, double fine, double lo, double hi) {
  if (!(fine > 0.0)) return hi;
  return std::clamp(std::log2(coarse / fine), lo, hi);
}

// Error of I_n against the converged image from d_n = ||I_n − I_2n||: the geometric tail
// d_n·(1 + 2^−p + 2^−2p + …).
double richardson_error(double difference, double order) { return difference / (1.0 - std::exp2(-order)); }

struct RenderKey {
  int slices;
  Precision precision;
  int light_width, light_height;
  auto operator<=>(const RenderKey&) const = default;
};

class Calibrator {
 public:
  Calibrator(Engine& engine, const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
             const RenderSettings& small, const ErrorTargetOptions& options, ErrorTargetChoice& choice)
      : engine_(engine), tf_(tf), camera_(camera), lights_(lights), small_(small), options_(options),
        choice_(choice) {}

  Result<const Image*> image(int slices, Precision precision, glm::ivec2 light) {
    const RenderKey key{slices, precision, light.x, light.y};
    if (auto it = images_.find(key); it != images_.end()) return &it->second;
    RenderSettings s = small_;
    s.slices = slices, s.precision = precision;
    s.light_buffer_width = light.x, s.light_buffer_height = light.y;
    if (options_.on_progress) {
      std::string what = "calibration: " + std::to_string(slices) + " slices, " + to_string(precision);
      if (light.x > 0) what += ", light buffer " + std::to_string(light.x) + "x" + std::to_string(light.y);
      options_.on_progress(what);
    }
    RenderStats stats;
    VKVOL_ASSIGN(Image rendered, engine_.render(tf_, camera_, lights_, s, &stats));
    choice_.calibration.push_back({slices, precision, light.x, light.y, stats.host_ms});
    return &images_.emplace(key, std::move(rendered)).first->second;
  }

 private:
  Engine& engine_;
  const TransferFunction& tf_;
  const Camera& camera_;
  std::span<const Light> lights_;
  RenderSettings small_;
  const ErrorTargetOptions& options_;
  ErrorTargetChoice& choice_;
  std::map<RenderKey, Image> images_;
};

// Slice counts doubling from rung to rung, with their estimated errors.
struct SliceModel {
  std::vector<SliceErrorEstimate> rungs;  // ascending; the finest has difference 0 (nothing above it)

  // Power law between the calibrated counts: e(m) = e(n_i)·(n_i/m)^p_i for n_i ≤ m ≤ n_i+1.
  double error_at(int slices) const {
    const SliceErrorEstimate* below = &rungs.front();
    for (const SliceErrorEstimate& r : rungs)
      if (r.slices <= slices) below = &r;
    return below->error * std::pow(double(below->slices) / double(slices), below->order);
  }
  // The smallest count whose error is ≤ budget, within the calibrated range (the finest if none).
  int smallest_within(double budget) const {
    if (rungs.front().error <= budget) return rungs.front().slices;
    for (std::size_t i = 0; i + 1 < rungs.size(); ++i) {
      const SliceErrorEstimate& r = rungs[i];
      if (rungs[i + 1].error > budget) continue;
      const int m = int(std::ceil(r.slices * std::pow(r.error / budget, 1.0 / r.order) - 1e-9));
      return std::clamp(m, r.slices, rungs[i + 1].slices);
    }
    return rungs.back().slices;
  }
};

// Differences between successive rungs relative to the finest image, then per rung the order and
// the Richardson error. Needs three rungs or more.
using Rung = std::pair<int, const Image*>;
SliceModel fit_slices(const std::vector<Rung>& rungs) {
  const double norm = rms(*rungs.back().second);
  std::vector<double> d(rungs.size() - 1);
  for (std::size_t i = 0; i + 1 < rungs.size(); ++i)
    d[i] = norm > 0.0 ? compare_images(*rungs[i].second, *rungs[i + 1].second).rmse / norm : 0.0;
  SliceModel model;
  for (std::size_t i = 0; i < rungs.size(); ++i) {
    SliceErrorEstimate e;
    e.slices = rungs[i].first;
    if (i + 1 < rungs.size()) {
      e.difference = d[i];
      e.order = i + 2 < rungs.size() ? fitted_order(d[i], d[i + 1], kMinOrder, kMaxOrder) : model.rungs.back().order;
      e.error = richardson_error(d[i], e.order);
    } else {
      e.order = model.rungs.back().order;  // the finest rung: one step on from the one below
      e.error = model.rungs.back().error * std::exp2(-e.order);
    }
    model.rungs.push_back(e);
  }
  return model;
}

std::string percent(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g%%", 100.0 * v);
  return buf;
}

}  // namespace

Result<ErrorTargetChoice> choose_for_error(Engine& engine, const Volume& volume, const TransferFunction& tf,
                                           const Camera& camera, std::span<const Light> lights,
                                           const RenderSettings& base, double target,
                                           const ErrorTargetOptions& options) {
  if (!(target > 0.0 && target < 1.0))
    return make_error(ErrorCode::InvalidArgument, "choose_for_error: target must be in (0, 1), got " + std::to_string(target));
  if (!(options.safety >= 1.0) || options.calibration_width < 1 || options.max_light_buffer < 1)
    return make_error(ErrorCode::InvalidArgument, "choose_for_error: bad options (safety >= 1, sizes >= 1)");
  VKVOL_TRY(base.validate());
  const auto start = std::chrono::steady_clock::now();

  ErrorTargetChoice choice;
  choice.target = target;
  choice.settings = base;
  choice.settings.sample_distance_world = 0.0;
  const bool lit = is_lit(base.technique);
  // The light buffer keeps its absolute size in calibration (the full-size frame's, as the plan
  // sizes it): its floor depends on its texel size in the volume, not on the eye image's.
  glm::ivec2 requested_light(0);
  if (lit && !lights.empty()) {
    const plan::LightBufferSize size = plan::light_buffer_size(base, plan::describe(volume), lights[0]);
    requested_light = {size.width, size.height};
  }

  // Calibration image: at most calibration_width wide, same aspect, so the camera frames it alike.
  RenderSettings small = choice.settings;
  small.width = std::min(base.width, options.calibration_width);
  small.height = std::max(1, int(std::lround(double(base.height) * small.width / base.width)));
  Calibrator calibrator(engine, tf, camera, lights, small, options, choice);

  const double budget = target / options.safety;
  // Lit techniques share the budget with the light floor: slices get half at first, the rest of
  // what the light buffer leaves once its floor is known.
  const double first_slice_budget = lit ? budget / 2.0 : budget;

  // The slice ladder, starting near a quarter of the voxel rate and doubling.
  const double voxels = voxels_along_view(volume, camera.view_dir());
  const int cap = std::min(RenderSettings::kMaxSlices, std::max(64, floor_pow2(16.0 * voxels)));
  std::vector<Rung> rungs;
  auto rung = [&](int slices) -> Result<Rung> {
    VKVOL_ASSIGN(const Image* image, calibrator.image(slices, Precision::Float32, requested_light));
    return Rung(slices, image);
  };
  for (int n = std::clamp(floor_pow2(voxels / 4.0), 8, cap / 4); rungs.size() < 3; n *= 2) {
    VKVOL_ASSIGN(auto r, rung(n));
    rungs.push_back(r);
  }
  SliceModel model = fit_slices(rungs);
  while (model.rungs.back().error > first_slice_budget && rungs.back().first * 2 <= cap) {
    VKVOL_ASSIGN(auto r, rung(rungs.back().first * 2));
    rungs.push_back(r);
    model = fit_slices(rungs);
  }
  while (model.rungs.front().error <= first_slice_budget && rungs.front().first / 2 >= kMinSlices) {
    VKVOL_ASSIGN(const Rung coarser, rung(rungs.front().first / 2));
    std::vector<Rung> extended{coarser};
    extended.insert(extended.end(), rungs.begin(), rungs.end());
    rungs = std::move(extended);
    model = fit_slices(rungs);
  }

  // The light-buffer floor: the buffer at L against 2L, with the order from L/2, measured at the
  // calibrated count just above the provisional choice (at most kLightSlices: the floor hardly
  // depends on the count). While it takes more than half the budget, L doubles and is measured
  // again up to kLightMeasuredMax; beyond that the fitted order extrapolates, up to the cap.
  glm::ivec2 light = requested_light;
  if (lit) {
    const int provisional = model.smallest_within(first_slice_budget);
    int at = rungs.back().first;
    for (const auto& r : rungs)
      if (r.first >= provisional) {
        at = r.first;
        break;
      }
    at = std::min(at, std::max(kLightSlices, rungs.front().first));
    auto light_floor = [&](glm::ivec2 size) -> Result<double> {
      const glm::ivec2 half = glm::max(size / 2, glm::ivec2(1)), twice = size * 2;
      VKVOL_ASSIGN(const Image* i_half, calibrator.image(at, Precision::Float32, half));
      VKVOL_ASSIGN(const Image* i_size, calibrator.image(at, Precision::Float32, size));
      VKVOL_ASSIGN(const Image* i_twice, calibrator.image(at, Precision::Float32, twice));
      const double norm = rms(*i_twice);
      const double d_coarse = norm > 0.0 ? compare_images(*i_half, *i_size).rmse / norm : 0.0;
      const double d_fine = norm > 0.0 ? compare_images(*i_size, *i_twice).rmse / norm : 0.0;
      choice.light_order = fitted_order(d_coarse, d_fine, kMinLightOrder, kMaxLightOrder);
      return richardson_error(d_fine, choice.light_order);
    };
    const int measured_max = std::min({kLightMeasuredMax, options.max_light_buffer, RenderSettings::kMaxImageSize});
    VKVOL_ASSIGN(double floor, light_floor(light));
    while (floor > budget / 2.0 && std::max(light.x, light.y) * 2 <= options.max_light_buffer) {
      light *= 2;
      if (std::max(light.x, light.y) * 2 <= measured_max) {
        VKVOL_ASSIGN(floor, light_floor(light));
      } else {
        floor *= std::exp2(-choice.light_order);
      }
    }
    choice.light_error = floor;
  }

  const double slice_budget = budget - choice.light_error;
  int slices = slice_budget > 0.0 ? model.smallest_within(slice_budget) : rungs.back().first;
  choice.slice_estimates = model.rungs;
  choice.slice_error = model.error_at(slices);

  // The small image averages what the full one resolves (thin structures alias at low counts), so
  // the choice is checked at the full size: the chosen count against twice it, with the order
  // the ladder fitted there. While that overruns the slice budget, the count doubles (up to the
  // cap) and is checked again.
  if (options.full_size_check && small.width < base.width && slice_budget > 0.0) {
    RenderSettings full_size = choice.settings;
    full_size.precision = Precision::Float32;
    if (lit) full_size.light_buffer_width = light.x, full_size.light_buffer_height = light.y;
    auto render_full = [&](int n) -> Result<Image> {
      full_size.slices = n;
      if (options.on_progress) options.on_progress("full-size check: " + std::to_string(n) + " slices");
      RenderStats stats;
      VKVOL_ASSIGN(Image image, engine.render(tf, camera, lights, full_size, &stats));
      choice.calibration.push_back({n, Precision::Float32, full_size.light_buffer_width,
                                    full_size.light_buffer_height, stats.host_ms});
      return image;
    };
    VKVOL_ASSIGN(Image at, render_full(slices));
    for (;;) {
      const int twice = slices * 2;
      if (twice > RenderSettings::kMaxSlices) break;
      VKVOL_ASSIGN(Image finer, render_full(twice));
      const double norm = rms(finer);
      const double difference = norm > 0.0 ? compare_images(at, finer).rmse / norm : 0.0;
      double order = model.rungs.front().order;
      for (const SliceErrorEstimate& r : model.rungs)
        if (r.slices <= slices) order = r.order;
      choice.full_size_slice_error = richardson_error(difference, order);
      if (choice.full_size_slice_error <= slice_budget || twice > cap) break;
      slices = twice;
      at = std::move(finer);
    }
    choice.calibration_slice_error = model.error_at(slices);
    choice.slice_error = std::max(choice.calibration_slice_error, choice.full_size_slice_error);
  }

  // 16F only when its floor at this count is well under the target and the sum still fits.
  VKVOL_ASSIGN(const Image* full, calibrator.image(slices, Precision::Float32, light));
  VKVOL_ASSIGN(const Image* half_float, calibrator.image(slices, Precision::Float16, light));
  const double norm = rms(*full);
  const double float16_floor = norm > 0.0 ? compare_images(*half_float, *full).rmse / norm : 0.0;
  const bool float16 =
      float16_floor <= target / 4.0 && choice.slice_error + choice.light_error + float16_floor <= budget;
  choice.precision_error = float16 ? float16_floor : 0.0;

  choice.settings.slices = slices;
  choice.settings.precision = float16 ? Precision::Float16 : Precision::Float32;
  if (lit) {
    choice.settings.light_buffer_width = light.x;
    choice.settings.light_buffer_height = light.y;
  }
  choice.predicted_error = choice.slice_error + choice.light_error + choice.precision_error;
  if (choice.predicted_error > target) {
    choice.reachable = false;
    choice.warning = "target " + percent(target) + " not reachable: predicted " + percent(choice.predicted_error) +
                     " at " + std::to_string(slices) + " slices";
    if (lit) choice.warning += ", light buffer " + std::to_string(light.x) + "x" + std::to_string(light.y) + " (light floor " + percent(choice.light_error) + ")";
  }
  choice.calibration_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return choice;
}

std::string describe(const ErrorTargetChoice& c) {
  const RenderSettings& s = c.settings;
  std::string text = std::to_string(s.slices) + " slices, " + to_string(s.precision);
  if (s.light_buffer_width > 0)
    text += ", light buffer " + std::to_string(s.light_buffer_width) + "x" + std::to_string(s.light_buffer_height);
  text += ", predicted error " + percent(c.predicted_error) + " (slices " + percent(c.slice_error);
  if (c.full_size_slice_error > 0.0)
    text += ": " + percent(c.full_size_slice_error) + " at the full size, " + percent(c.calibration_slice_error) +
            " predicted from the calibration image";
  if (s.light_buffer_width > 0) text += ", light buffer " + percent(c.light_error);
  text += ", precision " + percent(c.precision_error) + ") for target " + percent(c.target) + "; " +
          std::to_string(c.calibration.size()) + " calibration renders in " +
          std::to_string(long(std::lround(c.calibration_ms))) + " ms";
  return text;
}

}  // namespace vkvol
