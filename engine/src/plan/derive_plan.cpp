#include <algorithm>
#include <cmath>
#include <sstream>

#include "plan/frame_plan.h"
#include "scene/diffusion.h"
#include "slicing/fragment_count.h"
#include "slicing/plane_box.h"
#include "util/text.h"

namespace vkvol::plan {
namespace {

using util::short_number;

ResourceNeed need(Resource role, std::string name, TexelFormat format, int w, int h = 1, int d = 1, int count = 1) {
  return {role, std::move(name), format, w, h, d, count};
}

int nonzero(const std::vector<std::uint32_t>& counts, std::size_t limit) {
  int n = 0;
  for (std::size_t i = 0; i < std::min(limit, counts.size()); ++i) n += counts[i] > 0 ? 1 : 0;
  return n;
}

std::string percent(double fraction) {
  std::ostringstream out;
  out.precision(2);
  out << 100.0 * fraction << "%";
  return out.str();
}

// The terms of the lit techniques, and the path translucency records on.
void plan_terms(const PlanInputs& in, FramePlan& plan) {
  const RenderSettings& s = in.settings;
  const TransferFunction& tf = in.tf;
  std::vector<PlanTerm>& terms = plan.report.terms;
  if (!is_lit(s.technique)) return;
  const bool dark = light_is_dark(in.lights[0]);
  plan.light_passes = !(in.prune && dark);
  terms.push_back({"light passes", plan.light_passes,
                   !in.prune ? "pruning off"
                   : dark    ? "the light has zero intensity or colour: eye samples only attenuate"
                             : "the light carries energy"});
  const bool weight = tf.surface.weight > 0.0;
  plan.surface_shading = !in.prune || (weight && !dark);
  terms.push_back({"surface shading", plan.surface_shading,
                   !in.prune ? "pruning off"
                   : !weight ? "surface weight is 0: S = 0 everywhere, no gradient volume"
                   : dark    ? "the light is dark: shading multiplies zero radiance"
                             : "surface weight > 0"});
  if (s.technique != Technique::Translucent) return;
  const bool physical = tf.indirect.model == IndirectModel::Physical;
  const bool transport = !indirect_equals_direct(in.table);
  const bool blur = tf.indirect.blur_angle_deg > 0.0;
  plan.indirect_light = !in.prune || ((physical || transport || blur) && !dark);
  terms.push_back({"indirect light", plan.indirect_light,
                   !in.prune  ? "pruning off"
                   : dark      ? "the light is dark"
                   : physical  ? "physical model: diffuse fluence from the albedo, sigma and g"
                   : transport ? "transport colours differ from 1 - alpha"
                   : blur      ? "blur angle > 0"
                               : "transport = 1 - alpha and no blur: indirect light equals direct"});
  // Neither term: the eye pass is half-angle's (max(T_d, T_i) = T_d) and so is the light. The two
  // light passes round differently (blending rasterized slices into a one-channel buffer vs a
  // full-screen pass computing in 32-bit and storing the buffer's format): on the wax scene ~3e-6
  // relative at 32f but ~3e-5 at 16f, so only 32f switches, and a dark light, whose buffer no
  // sample's colour depends on.
  const bool same_model = !plan.indirect_light;  // both eye shaders shade surfaces alike
  if (same_model && (s.precision == Precision::Float32 || dark)) plan.technique = Technique::HalfAngle;
  terms.push_back({"translucent path", plan.technique == Technique::Translucent,
                   plan.technique == Technique::HalfAngle ? "no indirect light: runs as half-angle"
                   : plan.indirect_light                  ? "the indirect light needs its ping-pong buffers"
                                                          : "below 32f the half-angle light pass would round differently"});
}

// Pre-integration doubles the volume fetches of a pass (a slab's front and back samples), so Auto
// takes it only where point samples visibly miss material: where σ climbs by at least half its
// maximum within 16 table entries (1/64 of the value range), steep enough that two samples a slab
// apart straddle the climb, and a slab at that σ is not transparent (optical depth ≥ 0.01, so what
// is missed shows).
void plan_preintegration(const PlanInputs& in, FramePlan& plan) {
  const Preintegration asked = in.settings.preintegration;
  std::string why;
  bool on = false;
  if (plan.technique == Technique::AxisAligned) {
    why = "axis-aligned slices sample 2D stacks, one value per slice";
  } else if (plan.technique == Technique::Translucent) {
    why = "not implemented for translucency's indirect light";
  } else if (asked == Preintegration::Off) {
    why = "not asked for (RenderSettings::preintegration)";

  } else if (asked == Preintegration::On) {
    on = true;
    why = "asked for (RenderSettings::preintegration)";
  } else {
    const std::vector<glm::vec4>& e = in.table.entries;
    float max_sigma = 0.0f;
    for (const glm::vec4& v : e) max_sigma = std::max(max_sigma, v.a);
    constexpr std::size_t kSpan = 16;
    float steepest = 0.0f;
    for (std::size_t i = 0; i + kSpan < e.size(); ++i) steepest = std::max(steepest, std::abs(e[i + kSpan].a - e[i].a));
    const double slab_depth = double(max_sigma) * plan.slice_spacing_world;
    on = max_sigma > 0.0f && steepest >= 0.5f * max_sigma && slab_depth >= 0.01;
    const std::string climb = "σ changes by " + percent(max_sigma > 0.0f ? double(steepest / max_sigma) : 0.0) +
                              " of its maximum within 1/64 of the value range";
    why = on ? "auto: " + climb + ", a slab's optical depth up to " + short_number(slab_depth)
             : max_sigma <= 0.0f ? "auto: nothing is opaque"
             : !(steepest >= 0.5f * max_sigma)
                 ? "auto: the transfer function is smooth (" + climb + "): a second fetch would buy little"
                 : "auto: slabs are nearly transparent (optical depth up to " + short_number(slab_depth) + ")";
  }
  plan.preintegrated = plan.report.preintegrated = on;
  plan.report.terms.push_back({"pre-integration", on, why});
}

// Early ray termination. Whether it runs is a cost question only (a stopped pixel is within the
// stated bound either way). First whether any ray can saturate at all: the densest material along
// the longest path through the drawn box, plus a few slices' paths for perspective and half-angle
// obliquity. Then whether enough of the eye work lies behind the saturation points to pay for the
// saturation passes (termination_estimate.h).
void plan_termination(const PlanInputs& in, bool eye_front_to_back, glm::dvec3 eye_axis, double eye_spacing,
                      FramePlan& plan) {
  const RenderSettings& s = in.settings;
  RenderPlan& r = plan.report;
  float max_sigma = 0.0f;
  for (const glm::vec4& e : in.table.entries) max_sigma = std::max(max_sigma, e.a);
  const double max_depth = double(max_sigma) * (in.draw_region.box.diagonal() + 4.0 * eye_spacing);
  const double needed_depth = -std::log1p(-std::min(s.termination_opacity, 1.0));  // alpha A ⇔ depth −ln(1 − A)
  const std::string threshold = short_number(s.termination_opacity);
  std::string why;
  if (plan.technique == Technique::AxisAligned) why = "axis-aligned slicing composites back to front";
  else if (!in.early_termination) why = "EngineTuning::early_termination off";
  else if (!(s.termination_opacity < 1.0)) why = "termination opacity 1";
  else if (!eye_front_to_back) why = "the eye composites back to front: the light faces the camera";
  else if (!in.termination_mask) why = "the device has no stencil attachment format";
  else if (r.slices_drawn == 0) why = "no slice is drawn";
  else if (max_depth < needed_depth)
    why = "no ray reaches alpha " + threshold + ": optical depth at most " + short_number(max_depth);
  const int interval = saturation_interval(plan.technique);
  if (why.empty() && r.slices_drawn <= interval)
    why = "at most " + std::to_string(interval) + " drawn slices: no saturation pass would run";
  std::string predicted;  // what the estimate says, when it decided
  if (why.empty() && in.force_early_termination) {
    predicted = "forced on (EngineTuning::force_early_termination)";
  } else if (why.empty() && in.coarse) {
    const EyeSlicing slicing{in.matrices, in.camera.view_dir(), eye_axis, eye_spacing, in.draw_region.box,
                             s.width, s.height, r.slices_drawn, interval};
    const TerminationEstimate e = estimate_termination(*in.coarse, in.table, slicing, needed_depth, is_lit(s.technique));
    predicted = "predicted " + percent(e.saved_fraction()) + " of eye fragments past alpha " + threshold + " (" +
                percent(e.saturated_rays) + " of covered rays saturate)";
    if (!e.pays())
      why = predicted + ": " + std::to_string(e.saturation_passes) + " saturation passes would cost more";
  }
  r.early_termination = why.empty();
  if (r.early_termination) {
    why = (predicted.empty() ? "pixels stop at alpha " + threshold : predicted) + "; a saturation pass every " +
          std::to_string(interval) + " drawn slices";
    // One pixel of margin for rasterization at the rectangle's edge.
    plan.termination = TerminationSchedule{
        interval, termination_threshold(s.termination_opacity),
        slicing::project_box_rect(in.matrices.view_proj, in.draw_region.box, s.width, s.height, 1.0)};
    // View-aligned slices then composite front to back, one draw per chunk.
    if (plan.technique == Technique::ViewAligned) r.eye_draws = (r.slices_drawn + interval - 1) / interval;
  }
  r.terms.push_back({"early termination", r.early_termination, why});
}

// The terms the engine's geometry and storage decide: the volume texture's format, the tight box
// and brick skipping.
void plan_storage_terms(const PlanInputs& in, FramePlan& plan) {
  std::vector<PlanTerm>& terms = plan.report.terms;
  const TexelFormat vf = in.volume.format;
  terms.push_back({"volume texture", true,
                   vf == TexelFormat::R8Unorm    ? "8-bit voxels as stored: R8_UNORM"
                   : vf == TexelFormat::R16Unorm ? "16-bit voxels as stored: R16_UNORM (int16 offset by 32768)"
                                                 : "float voxels as stored: R32_SFLOAT"});
  // Empty-space skipping happens in the geometry, so it is reported with the storage.
  const slicing::DataBounds* b = in.bounds;
  const std::string bricks_seen =
      b ? std::to_string(b->visible_bricks) + " of " + std::to_string(b->total_bricks) + " bricks of 16³ visible" : "";
  terms.push_back({"tight box", b != nullptr,
                   b ? "slices clipped to the visible bricks' box: " + bricks_seen : "tight bounds off"});
  const std::size_t planes = in.settings.clip_planes.size();
  const std::string planes_text = std::to_string(planes) + " clip plane" + (planes == 1 ? "" : "s");
  terms.push_back({"clipping", !plan.clips.empty(),
                   plan.clips.empty() ? "nothing clipped"
                                      : (in.settings.crop ? (planes ? "the crop box and " + planes_text : "the crop box")
                                                          : planes_text) +
                                            " cut every slice polygon" +
                                            (plan.technique == Technique::Translucent && plan.light_passes
                                                 ? " and every light texel"
                                                 : "")});
  terms.push_back({"brick skipping", !in.draw_region.bricks.empty(),
                   !b || !in.brick_skipping ? "brick skipping off"
                   : in.draw_region.bricks.empty()
                       ? "nothing visible to narrow to"
                       : "each slice cut to the hull of the " + std::to_string(in.draw_region.bricks.size()) +
                             " surface bricks it crosses"});
}

// Translucency's light passes: the blur's taps and the texels each of the first `passes` draws.
// Pass i can change only texels its slice covers (the light's view of the slice plane inside the
// grown box) and texels the blur reaches from ones changed before; both light buffers start
// unattenuated and each pass rewrites all its predecessor changed, so outside that growing
// rectangle the buffer written holds the right value already. Early passes, near the box corner
// closest to the light, draw a small part of the region. Within a pass's rectangle only the slice's
// own texels sample the medium; the rest (most of it, once the blur has spread) only blur.
// Unpruned, every pass draws the region and samples it all.
void plan_translucent_light_passes(const slicing::HalfAngleSlicing& hp, std::size_t passes, bool prune,
                                   bool fractional_taps, LightView& lv, const Box& draw_box) {
  const double v = lv.blur_variance_texels;
  constexpr double kFractionalWeight = 0.2;
  if (v > 0.0 && fractional_taps && v > 2.0 * kFractionalWeight) {
    // distance² + f(1 − f) = v/(2w): a fixed point, f(1 − f) ≤ 1/4 moving it little.
    const double target = v / (2.0 * kFractionalWeight);
    double d = std::sqrt(target);
    for (int i = 0; i < 8; ++i) {
      const double f = d - std::floor(d);
      d = std::sqrt(std::max(target - f * (1.0 - f), 1.0));
    }
    lv.blur_tap_weight = kFractionalWeight;
    lv.blur_tap_distance = d;
    lv.blur_tap_offset = int(std::ceil(d));
  } else if (v > 0.0) {
    // The smallest whole offset whose outer weight stays ≤ 1/4 (a non-negative centre).
    lv.blur_tap_offset = std::max(1, int(std::ceil(std::sqrt(2.0 * v))));
    lv.blur_tap_weight = v / (2.0 * double(lv.blur_tap_offset) * double(lv.blur_tap_offset));
    lv.blur_tap_distance = lv.blur_tap_offset;
  }
  lv.grow_world = 1.5 * lv.texel_world;
  const Box attenuating{draw_box.min - glm::dvec3(lv.grow_world), draw_box.max + glm::dvec3(lv.grow_world)};
  slicing::PixelRect changed;
  for (std::size_t i = 0; i < passes; ++i) {
    const std::vector<glm::dvec3> slice = slicing::intersect_plane_box(attenuating, hp.axis, hp.offsets[i]);
    const slicing::PixelRect covered =
        slicing::project_points_rect(lv.matrices.view_proj, slice, lv.width, lv.height, 1.0);
    changed = slicing::bounding_union(slicing::grown(changed, lv.blur_tap_offset), covered);
    lv.pass_rects.push_back(prune ? slicing::intersection(changed, lv.region) : lv.region);
    lv.pass_footprints.push_back(prune ? slicing::intersection(covered, lv.pass_rects.back()) : lv.region);
  }
}

}  // namespace

double light_view_extent(const Light& light, const Box& box) {
  return light.type == LightType::Directional ? box.diagonal() * 1.01 : box.diagonal();
}

LightBufferSize light_buffer_size(const RenderSettings& s, const VolumeDesc& volume, const Light& light) {
  if (s.light_buffer_width > 0 && s.light_buffer_height > 0)
    return {s.light_buffer_width, s.light_buffer_height, "as asked"};
  const glm::dvec3 spacing = volume.bounds.size() / glm::dvec3(glm::max(volume.dims - 1, glm::ivec3(1)));
  const double voxel = std::max(std::min({spacing.x, spacing.y, spacing.z}), 1e-30);
  const double voxels_across = light_view_extent(light, volume.bounds) / voxel;
  const int side = std::min(s.width, s.height);
  const double scale = std::clamp(voxels_across / double(side), 1.0, 2.0);
  const int w = std::min(int(std::ceil(s.width * scale)), RenderSettings::kMaxImageSize);
  const int h = std::min(int(std::ceil(s.height * scale)), RenderSettings::kMaxImageSize);
  const std::string voxels = std::to_string(int(std::lround(voxels_across))) + " voxels across the light's view";
  if (scale <= 1.0) return {w, h, "the image's size, finer than the " + voxels};
  if (scale < 2.0) return {w, h, "raised from the image's size to a texel per voxel: " + voxels};
  return {w, h, "twice the image's side, the most it is raised, towards the " + voxels};
}

VolumeDesc describe(const VolumeView& volume) { return {volume.bounds(), volume.dims, volume_format(volume.type)}; }

std::uint64_t ResourceNeed::bytes() const {
  return std::uint64_t(width) * std::uint64_t(height) * std::uint64_t(depth) * texel_bytes(format) *
         std::uint64_t(count);
}

const ResourceNeed* FramePlan::resource(Resource role) const {
  for (const ResourceNeed& r : resources)
    if (r.role == role) return &r;
  return nullptr;
}

bool light_is_dark(const Light& light) {
  return !(light.intensity > 0.0) || glm::all(glm::lessThanEqual(light.color, glm::dvec3(0.0)));
}

bool indirect_equals_direct(const TransferTable& table) {
  if (table.indirect.empty()) return true;  // no transport colours: τ_i = σ by definition
  for (std::size_t i = 0; i < table.entries.size() && i < table.indirect.size(); ++i) {
    const float sigma = table.entries[i].a;
    for (int c = 0; c < 3; ++c)
      if (std::abs(table.indirect[i][c] - sigma) > 1e-6f * sigma) return false;
  }
  return true;
}

int saturation_interval(Technique technique) { return technique == Technique::ViewAligned ? 16 : 8; }

float termination_threshold(double opacity) {
  float t = float(opacity);
  if (double(t) < opacity) t = std::nextafter(t, 2.0f);
  return t;
}

double blur_variance_per_slice(const IndirectLight& indirect, double light_path) {
  const double t = std::tan(glm::radians(0.5 * indirect.blur_angle_deg));
  if (!(t > 0.0)) return 0.0;
  if (indirect.rule == BlurRule::PerSlice) {
    const double r = indirect.blur_reference_distance * t;
    return 0.25 * r * r;
  }
  return indirect.blur_reference_distance * t * t * light_path;
}

PrecisionChoice choose_precision(const RenderSettings& settings, bool cpu_device, const Box& box) {
  PrecisionChoice c{settings, ""};
  if (settings.precision != Precision::Auto) return c;
  constexpr int kFloat16Slices = 256;
  const double slices = settings.sample_distance_world > 0.0 ? box.diagonal() / settings.sample_distance_world
                                                              : double(settings.slices);
  if (cpu_device) {
    c.settings.precision = Precision::Float32;
    c.reason = "auto: a CPU driver blends 32f buffers as fast as 16f (translucency faster), with no rounding floor";
  } else if (settings.technique == Technique::Translucent) {
    c.settings.precision = Precision::Float32;
    c.reason = "auto: translucency's light buffers accumulate rounding in 16f";
  } else if (slices > kFloat16Slices) {
    c.settings.precision = Precision::Float32;
    c.reason = "auto: " + short_number(slices) + " slices: 16f's error floor grows past 0.5 % beyond " +
               std::to_string(kFloat16Slices);
  } else {
    c.settings.precision = Precision::Float16;
    c.reason = "auto: at most " + std::to_string(kFloat16Slices) + " slices on a GPU: 16f halves the bandwidth, "
               "its error floor stays under 0.5 %";
  }
  return c;
}

Result<FramePlan> derive_plan(const PlanInputs& given) {
  const RenderSettings& s = given.settings;
  FramePlan plan;
  // Clipping: the shaders weight each sample by the part of its slab inside the half-spaces
  // (shaders/include/clip.glsl), so the polygons are cut a slice spacing outside them, where
  // that part falls to zero, and the drawn box shrinks to the crop box grown as much; the rest of
  // the plan (termination footprint, light region) follows.
  plan.clips = s.clip_half_spaces();
  PlanInputs in = given;
  std::vector<ClipPlane> polygon_clips;
  const auto clip_region = [&](double spacing) {
    polygon_clips = plan.clips;
    for (ClipPlane& c : polygon_clips) c.offset += spacing;
    in.draw_region.clips = polygon_clips;
    if (s.crop) {
      const Box cut{glm::max(in.draw_region.box.min, s.crop->min - spacing),
                    glm::min(in.draw_region.box.max, s.crop->max + spacing)};
      if (glm::all(glm::lessThanEqual(cut.min, cut.max))) in.draw_region.box = cut;
    }
    plan.draw_box = in.draw_region.box;
  };
  RenderPlan& r = plan.report;
  if (s.precision == Precision::Auto)
    return make_error(ErrorCode::Internal, "derive_plan: precision auto must be chosen first (choose_precision)");
  r.requested = plan.technique = s.technique;
  r.precision = s.precision;
  r.pruned = in.prune;
  const bool lit = is_lit(s.technique);
  if (lit && in.lights.size() != 1)
    return make_error(ErrorCode::InvalidArgument, std::string("the ") + to_string(s.technique) +
                                                      " technique needs exactly one light (got " +
                                                      std::to_string(in.lights.size()) + ")");
  const Box box = in.volume.bounds;
  plan.draw_box = in.draw_region.box;
  if (in.brick) {
    if (s.technique == Technique::AxisAligned)
      return make_error(ErrorCode::InvalidArgument, "a brick of a larger volume renders view-aligned, half-angle or "
                                                    "translucent slicing, not axis-aligned");
    plan.brick = in.brick;
    plan.light_only = in.light_only;
    const glm::dvec3 lo = in.brick->min, hi = in.brick->max;
    r.terms.push_back({"brick", true,
                       "keeps the samples in [" + short_number(lo.x) + ", " + short_number(hi.x) + ") x [" +
                           short_number(lo.y) + ", " + short_number(hi.y) + ") x [" + short_number(lo.z) + ", " +
                           short_number(hi.z) + ") of the whole volume's slices" +
                           (!in.light_only                           ? ""
                            : s.technique == Technique::Translucent ? "; its light samples only"
                                                                     : "; light passes only (its transmittance map)")});
  }

  // Terms. Without pruning every term of the requested technique is on (the full model).
  plan_terms(in, plan);
  r.technique = plan.technique;
  r.light_passes = plan.light_passes;
  r.surface_shading = plan.surface_shading;
  r.indirect_light = plan.indirect_light;

  // Slices, their polygons (each slice set triangulated here, once) and the light's view.
  const LightBufferSize light_size =
      is_lit(plan.technique) ? light_buffer_size(s, in.volume, in.lights[0]) : LightBufferSize{s.width, s.height, ""};
  const int light_w = light_size.width, light_h = light_size.height;
  if (is_lit(plan.technique))
    r.terms.push_back({"light buffer size", true,
                       std::to_string(light_w) + "x" + std::to_string(light_h) + ", " +
                           (in.light_buffer_choice.empty() ? light_size.why : in.light_buffer_choice)});
  bool eye_front_to_back = false;  // the eye passes can composite front to back
  glm::dvec3 eye_axis{0.0};        // slice normal, eye passes in increasing dot(axis, p)
  switch (plan.technique) {
    case Technique::ViewAligned: {
      plan.view = slicing::plan_view_slices(box, in.camera, in.matrices.clip, s.slices, s.sample_distance_world);
      clip_region(plan.view.spacing_world);
      // Planes placed in the whole box, polygons cut to the visible data's region (outside it σ = 0).
      std::vector<double> offsets;
      for (double d : plan.view.depths) offsets.push_back(d + glm::dot(plan.view.eye, plan.view.axis));
      plan.eye = slicing::triangulate_planes(in.draw_region, plan.view.axis, offsets);
      plan.slices = int(plan.view.depths.size());
      plan.slice_spacing_world = plan.view.spacing_world;
      r.slices_drawn = nonzero(plan.eye.count, plan.eye.count.size());
      r.eye_draws = r.slices_drawn > 0 ? 1 : 0;  // one draw for every slice (back to front)
      plan.fragments = slicing::projected_pixels(plan.eye.vertices, in.matrices.view_proj, s.width, s.height);
      eye_front_to_back = true;  // in chunks, when terminating
      eye_axis = plan.view.axis;
      break;
    }
    case Technique::AxisAligned: {
      plan.axis = slicing::plan_axis_slices(box, in.volume.dims, in.camera.view_dir(), s.slices, s.sample_distance_world);
      clip_region(plan.axis.spacing_world);
      plan.eye = slicing::triangulate_axis_slices(box, plan.axis, polygon_clips);
      plan.slices = int(plan.axis.slices.size());  // drawn over the whole box, less what is clipped
      r.slices_drawn = nonzero(plan.eye.count, plan.eye.count.size());
      plan.slice_spacing_world = plan.axis.spacing_world;
      r.eye_draws = r.slices_drawn > 0 ? 1 : 0;
      break;
    }
    case Technique::HalfAngle:
    case Technique::Translucent: {
      const Light& light = in.lights[0];
      LightView& lv = plan.light_view;
      lv.width = light_w, lv.height = light_h;
      lv.direction = slicing::light_travel_direction(light, box);
      lv.matrices = slicing::light_matrices(light, box);
      plan.half_angle =
          slicing::plan_half_angle_slices(box, in.camera.view_dir(), lv.direction, s.slices, s.sample_distance_world);
      const slicing::HalfAngleSlicing& hp = plan.half_angle;
      clip_region(hp.spacing_world);
      plan.eye = slicing::triangulate_planes(in.draw_region, hp.axis, hp.offsets);
      plan.slices = int(hp.offsets.size());
      plan.slice_spacing_world = hp.spacing_world;
      r.slices_drawn = nonzero(plan.eye.count, plan.eye.count.size());
      plan.fragments = slicing::projected_pixels(plan.eye.vertices, in.matrices.view_proj, s.width, s.height);
      eye_front_to_back = hp.eye_front_to_back;
      eye_axis = hp.axis;  // offsets increase along it, the eye's order when front to back
      const std::size_t before_last = hp.offsets.empty() ? 0 : hp.offsets.size() - 1;
      if (plan.technique == Technique::HalfAngle) {
        r.eye_draws = r.slices_drawn;
        if (plan.light_passes) {
          // The light pass draws the slices grown by a light texel: otherwise texels on the box's
          // silhouette (seen from the light) are never written, and eye samples on faces the light
          // grazes would read unattenuated light through bilinear filtering. The margin samples the
          // clamped border voxels, i.e. the medium continued for less than a texel.
          lv.grow_world = 1.5 * box.diagonal() / double(std::min(light_w, light_h));
          plan.light = slicing::triangulate_planes(in.draw_region.grown(lv.grow_world), hp.axis, hp.offsets);
          r.light_draws = nonzero(plan.light.count, before_last);
          plan.fragments += slicing::projected_pixels(plan.light.vertices, lv.matrices.view_proj, light_w, light_h);
        }
      } else {
        lv.texel_world = light_view_extent(light, box) / double(std::min(light_w, light_h));
        const double light_path = hp.spacing_world / std::max(std::abs(glm::dot(hp.axis, lv.direction)), 1e-4);
        lv.blur_variance_texels =
            blur_variance_per_slice(effective_indirect(in.tf.indirect, in.table, s.phase_g), light_path) /
            (lv.texel_world * lv.texel_world);
        const double total_variance = lv.blur_variance_texels * double(hp.offsets.size());
        lv.region = slicing::project_box_rect(lv.matrices.view_proj, plan.draw_box, light_w, light_h,
                                              2.0 + std::ceil(4.0 * std::sqrt(std::max(total_variance, 0.0))));
        plan_translucent_light_passes(hp, plan.light_passes ? before_last : 0, in.prune,
                                      in.tf.indirect.model == IndirectModel::Physical, lv, plan.draw_box);
        r.eye_draws = plan.slices;  // every slice opens its scope
        r.light_draws = int(lv.pass_rects.size());
        for (const slicing::PixelRect& rect : lv.pass_rects) plan.fragments += rect.area();
      }
      break;
    }
  }
  if (plan.brick) {
    // Its infinite sides end where the polygons do: the box, grown by the light passes' margin.
    const auto within = [&](double grow) {
      return Box{glm::max(plan.brick->min, box.min - grow), glm::min(plan.brick->max, box.max + grow)};
    };
    plan.brick_eye_rect = slicing::project_box_rect(in.matrices.view_proj, within(0.0), s.width, s.height, 1.0);
    if (is_lit(plan.technique)) {
      // Two texels more than the box: an eye sample's bilinear light lookup reaches one beyond.
      // For translucency these are also the texels whose light samples the brick can own
      // (light_sample_inside in the shaders: the box grown by grow_world).
      const Box lit_box = within(plan.light_view.grow_world);
      plan.brick_light_rect = slicing::project_box_rect(plan.light_view.matrices.view_proj, lit_box,
                                                        plan.light_view.width, plan.light_view.height, 2.0);
      const glm::dvec3 h = plan.half_angle.axis;
      double lo = INFINITY, hi = -INFINITY;
      for (int c = 0; c < 8; ++c) {
        const glm::dvec3 corner((c & 1) ? lit_box.max.x : lit_box.min.x, (c & 2) ? lit_box.max.y : lit_box.min.y,
                                (c & 4) ? lit_box.max.z : lit_box.min.z);
        lo = std::min(lo, glm::dot(h, corner)), hi = std::max(hi, glm::dot(h, corner));
      }
      const std::vector<double>& offsets = plan.half_angle.offsets;
      const auto first = std::lower_bound(offsets.begin(), offsets.end(), lo - plan.half_angle.spacing_world);
      const auto end = std::upper_bound(offsets.begin(), offsets.end(), hi + plan.half_angle.spacing_world);
      plan.brick_first_slice = int(first - offsets.begin());
      plan.brick_slice_count = int(std::max<std::ptrdiff_t>(end - first, 0));
    }
  }
  const glm::dvec3 full = box.size(), drawn = glm::max(plan.draw_box.size(), glm::dvec3(0.0));
  const double full_volume = full.x * full.y * full.z;
  r.drawn_box_fraction = full_volume > 0.0 ? drawn.x * drawn.y * drawn.z / full_volume : 1.0;
  r.slices = plan.slices;
  r.light_passes_per_slice = r.light_draws > 0 ? 1 : 0;
  plan_preintegration(in, plan);
  r.terms.push_back({"buffer precision", true,
                     in.precision_choice.empty() ? std::string(to_string(s.precision)) + " as asked"
                                                 : to_string(s.precision) + std::string(", ") + in.precision_choice});
  plan_termination(in, eye_front_to_back, eye_axis, plan.slice_spacing_world, plan);
  plan_storage_terms(in, plan);

  // Resources, in the order --explain lists them; the memory report is their sum.
  const glm::ivec3 d = in.volume.dims;
  const TexelFormat vf = in.volume.format;
  std::vector<ResourceNeed>& res = plan.resources;
  res.push_back(need(Resource::Volume, "volume", vf, d.x, d.y, d.z));
  if (plan.technique == Technique::AxisAligned)
    res.push_back(need(Resource::AxisStacks, "axis slice stacks", vf, d.x, d.y, d.z, 3));
  const int table_size = int(in.table.entries.size());
  res.push_back(need(Resource::TransferTable, "transfer table", TexelFormat::Rgba32Float, table_size));
  const TexelFormat eye = eye_format(s.precision);
  res.push_back(need(Resource::EyeBuffer, "eye buffer", eye, s.width, s.height));
  res.push_back(need(Resource::EyeReadback, "eye readback", eye, s.width, s.height));
  if (plan.termination)
    res.push_back(need(Resource::TerminationMask, "termination mask", *in.termination_mask, s.width, s.height));
  if (plan.technique == Technique::HalfAngle)
    res.push_back(need(Resource::LightBuffer, "light buffer", light_format(s.precision), light_w, light_h));
  if (plan.technique == Technique::Translucent) {
    res.push_back(need(Resource::TranslucencyLightBuffers, "translucency light buffers",
                       translucent_light_format(s.precision), light_w, light_h, 1, 2));
    res.push_back(need(Resource::IndirectTable, "indirect extinction table", TexelFormat::Rgba32Float, table_size));
  }
  if (plan.preintegrated)
    res.push_back(need(Resource::PreintegratedTable, "pre-integrated table", TexelFormat::Rgba32Float, table_size,
                       table_size));
  if (plan.surface_shading)
    res.push_back(need(Resource::GradientVolume, "gradient volume", TexelFormat::Rgba32Float, d.x, d.y, d.z));
  if (plan.brick && plan.technique == Technique::Translucent) {
    res.push_back(need(Resource::LightSamples, "light samples", TexelFormat::R32Float, light_w, light_h, 1,
                       std::max(int(plan.half_angle.offsets.size()), 2)));
    if (plan.light_only)
      res.push_back(
          need(Resource::LightSamplesSlice, "light samples (one slice)", TexelFormat::R32Float, light_w, light_h));
  } else if (plan.brick && plan.technique == Technique::HalfAngle)
    res.push_back(need(Resource::LightHistory, "light history", light_format(s.precision), plan.brick_light_rect.width,
                       plan.brick_light_rect.height, 1, std::max(plan.brick_slice_count, 2)));
  const std::size_t vertices = plan.eye.vertices.size() + plan.light.vertices.size();
  res.push_back(need(Resource::SliceVertices, "slice vertices", TexelFormat::Rgb32Float, int(vertices)));
  for (const ResourceNeed& n : res) {
    r.buffers.push_back({n.name, format_name(n.format), n.width, n.height, n.depth, n.count, n.bytes()});
    r.device_bytes += n.bytes();
  }
  return plan;
}

}  // namespace vkvol::plan
