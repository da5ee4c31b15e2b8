#include "vkvol/presets.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "util/text.h"

namespace vkvol {
namespace {

std::string number(double v) { return util::short_number(v); }

// Colours are authored as display (sRGB) values, which is how one judges them, and stored linear.
double linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
glm::dvec3 srgb(double r, double g, double b) { return {linear(r), linear(g), linear(b)}; }

double voxel_length(glm::dvec3 s) { return std::min({s.x, s.y, s.z}); }

std::string percent(double fraction) {
  std::ostringstream out;
  out.precision(fraction < 0.1 ? 2 : 3);
  out << 100.0 * fraction << " %";
  return out.str();
}

// Where the structure lies in the values, from the histogram: above the dominant background mode
// (air, solvent, bulk, MRI background), transparent below `start`, ramping up to `top`, the value
// below which 99.5 % of the structure's voxels lie (so a few outliers do not stretch the ramp).
struct StructureSpan {
  double start = 0.0, top = 1.0;
  bool below = false;  // the background is the top of the range: the structure lies below it
  std::string reason;
};

StructureSpan structure_span(const Histogram& h) {
  StructureSpan span;
  const std::vector<HistogramMode> modes = h.modes(4);
  const HistogramMode* background = !modes.empty() && modes.front().fraction >= 0.05 ? &modes.front() : nullptr;
  if (background && background->low <= h.percentile(0.5) && background->high >= h.percentile(99.5)) background = nullptr;
  if (!background) {
    // No background to remove: the upper half of the values is the structure.
    span.start = h.percentile(50.0);
    span.top = h.percentile(99.5);
    span.reason = "no dominant background value: the upper half of the values shown, up to the 99.5th percentile";
  } else if (background->high >= h.percentile(99.5)) {
    // The background is the top of the range (inverted data): the structure lies below it.
    span.below = true;
    // At least the upper half of the values stays transparent, as below.
    span.start = std::min(background->low, h.percentile(50.0));
    const double below = h.fraction_below(span.start);
    span.top = h.percentile(100.0 * (0.005 * below));
    span.reason = "background at " + number(background->value) + " (" + percent(background->fraction) +
                  " of voxels) lies at the top of the range: values below " + number(span.start) + " shown";
  } else {
    // A small background mode (a few % of the voxels) leaves most of the box visible, which
    // renders as fog: at least the lower half of the values stays transparent.
    const double median = h.percentile(50.0);
    span.start = std::max(background->high, median);
    const double above = 1.0 - h.fraction_below(span.start);
    span.top = h.percentile(100.0 * (1.0 - 0.005 * above));
    span.reason = "background at " + number(background->value) + " (" + percent(background->fraction) +
                  " of voxels)" + (span.start > background->high ? " and the lower half of the values" : "") +
                  " transparent; ramp from " + number(span.start) + " to " + number(span.top) +
                  " (99.5 % of the voxels above it)";
  }
  if (!(span.top != span.start)) {
    // Degenerate data (constant, or nothing beyond the background): widen to the whole range.
    span.start = span.below ? h.value_max() : h.value_min();
    span.top = span.below ? h.value_min() : h.value_max();
    if (!(span.top != span.start)) span.top = span.start + (span.below ? -1.0 : 1.0);
  }
  return span;
}

// Points at fractions of a span: (fraction, colour, alpha per voxel).
struct Stop {
  double at;
  glm::dvec3 color;
  double alpha;
};

TransferFunction along(const StructureSpan& span, std::span<const Stop> stops, double reference_length) {
  TransferFunction tf;
  tf.reference_length = reference_length;
  for (const Stop& s : stops) {
    ControlPoint p;
    p.value = span.start + s.at * (span.top - span.start);
    p.color = s.color;
    p.alpha = s.alpha;
    tf.points.push_back(p);
  }
  if (span.below) std::reverse(tf.points.begin(), tf.points.end());
  return tf;
}

TransferFunction absolute(std::initializer_list<Stop> stops, double reference_length) {
  TransferFunction tf;
  tf.reference_length = reference_length;
  for (const Stop& s : stops) tf.points.push_back({s.at, s.color, s.alpha, std::nullopt});
  return tf;
}

// A warm sequential map, lightness rising with the value: brick red, orange, pale cream.
const std::array<Stop, 4> kAutoStops = {{{0.0, srgb(0.55, 0.20, 0.13), 0.0},
                                         {0.2, srgb(0.82, 0.42, 0.22), 0.04},
                                         {0.55, srgb(0.96, 0.70, 0.42), 0.25},
                                         {1.0, srgb(1.00, 0.93, 0.82), 0.6}}};
// Grey-warm, for MR, where colour carries no physical meaning.
const std::array<Stop, 4> kMrStops = {{{0.0, srgb(0.45, 0.40, 0.38), 0.0},
                                       {0.2, srgb(0.66, 0.60, 0.56), 0.05},
                                       {0.55, srgb(0.85, 0.80, 0.74), 0.3},
                                       {1.0, srgb(0.98, 0.96, 0.93), 0.65}}};

TransferFunction ct_bone(double l) {
  return absolute({{100.0, srgb(0.55, 0.35, 0.25), 0.0},
                   {200.0, srgb(0.80, 0.62, 0.45), 0.05},
                   {400.0, srgb(0.93, 0.85, 0.72), 0.35},
                   {1000.0, srgb(1.00, 0.97, 0.92), 0.75},
                   {2000.0, srgb(1.00, 1.00, 1.00), 0.9}},
                  l);
}

TransferFunction ct_soft_tissue(double l) {
  return absolute({{-150.0, srgb(0.85, 0.75, 0.45), 0.0},
                   {-60.0, srgb(0.85, 0.75, 0.45), 0.01},  // fat
                   {20.0, srgb(0.75, 0.30, 0.25), 0.03},   // muscle, organs
                   {80.0, srgb(0.85, 0.40, 0.32), 0.06},
                   {200.0, srgb(0.92, 0.85, 0.78), 0.25},  // bone
                   {600.0, srgb(1.00, 0.97, 0.92), 0.7}},
                  l);
}

TransferFunction ct_skin(double l) {
  return absolute({{-700.0, srgb(0.80, 0.55, 0.45), 0.0},
                   {-400.0, srgb(0.85, 0.62, 0.52), 0.05},
                   {-200.0, srgb(0.89, 0.69, 0.58), 0.5},
                   {0.0, srgb(0.93, 0.75, 0.62), 0.8},
                   {500.0, srgb(1.00, 0.95, 0.90), 0.9}},
                  l);
}

TransferFunction ct_lung(double l) {
  return absolute({{-1000.0, srgb(0.90, 0.50, 0.45), 0.0},
                   {-920.0, srgb(0.90, 0.50, 0.45), 0.0},
                   {-850.0, srgb(0.93, 0.55, 0.50), 0.03},
                   {-650.0, srgb(0.95, 0.65, 0.58), 0.08},
                   {-450.0, srgb(0.95, 0.70, 0.62), 0.0}},  // the chest wall and everything denser: clear
                  l);
}

// Density maps are shown at a contour of mean + 2σ of all voxels; denser matter rises to opaque.
TransferFunction density(const Histogram& h, double l, std::string* reason) {
  StructureSpan span;
  span.start = h.mean() + 2.0 * h.stddev();
  span.top = std::min(h.mean() + 6.0 * h.stddev(), h.percentile(99.99));
  if (!(span.top > span.start)) span.top = std::max(h.value_max(), span.start + std::max(h.stddev(), 1e-12));
  if (reason)
    *reason = "contour at mean + 2 sd = " + number(span.start) + " (mean " + number(h.mean()) + ", sd " +
              number(h.stddev()) + ")";
  const std::array<Stop, 3> stops = {{{0.0, srgb(0.25, 0.45, 0.75), 0.0},
                                      {0.08, srgb(0.45, 0.62, 0.85), 0.5},
                                      {1.0, srgb(0.95, 0.95, 0.85), 0.85}}};
  return along(span, stops, l);
}

constexpr Preset kPresets[] = {
    {"auto", "the default for data that is not CT: the dominant background value (air, solvent, bulk) "
             "transparent, a warm ramp over the structure above it"},
    {"ct-bone", "CT in HU: bone from 150 HU, ivory, opaque above 1000 HU; soft tissue and the table hidden"},
    {"ct-soft-tissue", "CT in HU: fat faint yellow, muscle and organs (0-100 HU) translucent red, bone white"},
    {"ct-skin", "CT in HU: the skin surface (-400 to 0 HU) opaque; what lies inside is hidden by it"},
    {"ct-lung", "CT in HU: lung tissue and vessels (-900 to -500 HU) faint pink, the chest wall clear"},
    {"mr-default", "MR in any units: background transparent, tissue placed from the histogram, grey-warm"},
    {"density", "density maps (cryo-EM, simulations): a surface at mean + 2 sd of the values, denser matter "
                "brighter and more opaque"},
};

}  // namespace

std::span<const Preset> presets() { return kPresets; }

const Preset* find_preset(std::string_view name) {
  for (const Preset& p : kPresets)
    if (p.name == name) return &p;
  return nullptr;
}

bool looks_like_ct(const Histogram& h) {
  if (h.total() == 0 || h.value_min() < -3100.0 || h.value_min() > -900.0 || h.value_max() < 300.0) return false;
  const double air = h.fraction_below(-900.0) - h.fraction_below(-1100.0);
  const double tissue = h.fraction_below(200.0) - h.fraction_below(-200.0);
  return air >= 0.02 && tissue >= 0.01;
}

Result<TransferFunction> make_preset(std::string_view name, const Volume& volume) {
  return make_preset(name, volume.histogram(), volume.spacing());
}

Result<TransferFunction> make_preset(std::string_view name, const Histogram& h, glm::dvec3 spacing) {
  const double l = voxel_length(spacing);
  if (name == "auto") return along(structure_span(h), kAutoStops, l);
  if (name == "mr-default") return along(structure_span(h), kMrStops, l);
  if (name == "ct-bone") return ct_bone(l);
  if (name == "ct-soft-tissue") return ct_soft_tissue(l);
  if (name == "ct-skin") return ct_skin(l);
  if (name == "ct-lung") return ct_lung(l);
  if (name == "density") return density(h, l, nullptr);
  std::string names;
  for (const Preset& p : kPresets) names += (names.empty() ? "" : ", ") + std::string(p.name);
  return make_error(ErrorCode::InvalidArgument, "no preset named '" + printable(name) + "' (presets: " + names + ")");
}

DefaultTransfer default_transfer_function(const Volume& volume) {
  return default_transfer_function(volume.histogram(), volume.spacing());
}

DefaultTransfer default_transfer_function(const Histogram& h, glm::dvec3 spacing) {
  DefaultTransfer d;
  if (looks_like_ct(h)) {
    d.preset = "ct-bone";
    d.tf = ct_bone(voxel_length(spacing));
    d.reason = "the values look like CT in Hounsfield units (" +
               percent(h.fraction_below(-900.0) - h.fraction_below(-1100.0)) + " of voxels are air near -1000)";
    return d;
  }
  const StructureSpan span = structure_span(h);
  d.preset = "auto";
  d.tf = along(span, kAutoStops, voxel_length(spacing));
  d.reason = span.reason;
  return d;
}

}  // namespace vkvol
