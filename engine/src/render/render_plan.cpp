#include "render/render_plan.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "render/early_termination.h"
#include "render/eye_target.h"
#include "render/half_angle.h"
#include "render/translucent.h"
#include "slicing/axis_slices.h"
#include "slicing/half_angle.h"
#include "slicing/view_slices.h"

namespace vkvol::render {
namespace {

struct FormatInfo {
  const char* name;
  std::uint64_t texel_bytes;
};

FormatInfo format_info(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R8_UNORM: return {"R8_UNORM", 1};
    case VK_FORMAT_R16_UNORM: return {"R16_UNORM", 2};
    case VK_FORMAT_R16_SFLOAT: return {"R16_SFLOAT", 2};
    case VK_FORMAT_R32_SFLOAT: return {"R32_SFLOAT", 4};
    case VK_FORMAT_R8G8B8A8_UNORM: return {"R8G8B8A8_UNORM", 4};
    case VK_FORMAT_R16G16B16A16_SFLOAT: return {"R16G16B16A16_SFLOAT", 8};
    case VK_FORMAT_R32G32B32A32_SFLOAT: return {"R32G32B32A32_SFLOAT", 16};
    case VK_FORMAT_S8_UINT: return {"S8_UINT", 1};
    case VK_FORMAT_D24_UNORM_S8_UINT: return {"D24_UNORM_S8_UINT", 4};
    case VK_FORMAT_D32_SFLOAT_S8_UINT: return {"D32_SFLOAT_S8_UINT", 8};
    default: return {"other", 4};
  }
}

PlanBuffer image_buffer(std::string name, VkFormat format, int w, int h, int d = 1, int count = 1) {
  const FormatInfo f = format_info(format);
  PlanBuffer b;
  b.name = std::move(name);
  b.format = f.name;
  b.width = w, b.height = h, b.depth = d, b.count = count;
  b.bytes = std::uint64_t(w) * std::uint64_t(h) * std::uint64_t(d) * f.texel_bytes * std::uint64_t(count);
  return b;
}

int nonzero(const std::vector<std::uint32_t>& counts, std::size_t limit) {
  int n = 0;
  for (std::size_t i = 0; i < std::min(limit, counts.size()); ++i) n += counts[i] > 0 ? 1 : 0;
  return n;
}

bool is_lit(Technique t) { return t == Technique::HalfAngle || t == Technique::Translucent; }

std::string short_number(double v) {
  std::ostringstream out;
  out.precision(4);
  out << v;
  return out.str();
}

std::string percent(double fraction) {
  std::ostringstream out;
  out.precision(2);
  out << 100.0 * fraction << "%";
  return out.str();
}

}  // namespace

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

Result<RenderPlan> derive_plan(const PlanInputs& in) {
  const RenderSettings& s = in.settings;
  const TransferFunction& tf = in.tf;
  RenderPlan plan;
  plan.requested = s.technique;
  plan.technique = s.technique;
  plan.pruned = in.prune;
  const bool lit = is_lit(s.technique);
  if (lit && in.lights.size() != 1)
    return make_error(ErrorCode::InvalidArgument, std::string("the ") + to_string(s.technique) +
                                                      " technique needs exactly one light (got " +
                                                      std::to_string(in.lights.size()) + ")");
  const Box box = in.volume.bounds();
  const glm::dvec3 full = box.size(), drawn = glm::max(in.draw_region.box.size(), glm::dvec3(0.0));
  const double full_volume = full.x * full.y * full.z;
  plan.drawn_box_fraction = full_volume > 0.0 ? drawn.x * drawn.y * drawn.z / full_volume : 1.0;

  // Terms. Without pruning every term of the requested technique is on (the full model).
  const bool dark = lit && light_is_dark(in.lights[0]);
  const bool translucent = s.technique == Technique::Translucent;
  if (lit) {
    plan.light_passes = !(in.prune && dark);
    plan.terms.push_back({"light passes", plan.light_passes,
                          !in.prune ? "pruning off"
                          : dark    ? "the light has zero intensity or colour: eye samples only attenuate"
                                    : "the light carries energy"});
  }
  if (translucent) {
    const bool weight = tf.surface.weight > 0.0;
    plan.surface_shading = !in.prune || (weight && !dark);
    plan.terms.push_back({"surface shading", plan.surface_shading,
                          !in.prune ? "pruning off"
                          : !weight ? "surface weight is 0: S = 0 everywhere, no gradient volume"
                          : dark    ? "the light is dark: shading multiplies zero radiance"
                                    : "surface weight > 0"});
    const bool transport = !indirect_equals_direct(in.table);
    const bool blur = tf.indirect.blur_angle_deg > 0.0;
    plan.indirect_light = !in.prune || ((transport || blur) && !dark);
    std::string why = !in.prune  ? "pruning off"
                      : dark     ? "the light is dark"
                      : transport ? "transport colours differ from 1 - alpha"
                      : blur      ? "blur angle > 0"
                                  : "transport = 1 - alpha and no blur: indirect light equals direct";
    plan.terms.push_back({"indirect light", plan.indirect_light, why});
    // Neither term: the eye pass is half-angle's (max(T_d, T_i) = T_d) and so is the light. The
    // two light passes round differently (blending rasterized slices into a one-channel buffer vs
    // a full-screen pass computing in 32-bit and storing the buffer's format): on the wax scene
    // ~3e-6 relative at 32f but ~3e-5 at 16f, so only 32f switches — and a dark light, whose
    // buffer no sample's colour depends on.
    const bool same_model = !plan.indirect_light && !plan.surface_shading;
    if (same_model && (s.precision == Precision::Float32 || dark)) plan.technique = Technique::HalfAngle;
    plan.terms.push_back({"translucent path", plan.technique == Technique::Translucent,
                          plan.technique == Technique::HalfAngle ? "no indirect light and no surface shading: runs as half-angle"
                          : plan.indirect_light                  ? "the indirect light needs its ping-pong buffers"
                          : plan.surface_shading                 ? "surface shading needs the translucent eye shader"
                                                                 : "below 32f the half-angle light pass would round differently"});
  }

  // Slices and passes, as the recording technique places them.
  const auto light_w = s.light_buffer_width > 0 ? s.light_buffer_width : s.width;
  const auto light_h = s.light_buffer_height > 0 ? s.light_buffer_height : s.height;
  std::uint64_t vertex_count = 0;
  bool eye_front_to_back = false;  // the eye passes can composite front to back
  double eye_spacing = 0.0;        // slice spacing (world), for the optical-depth bound below
  glm::dvec3 eye_axis{0.0};        // slice normal, eye passes in increasing dot(axis, p)
  switch (plan.technique) {
    case Technique::ViewAligned: {
      const slicing::SlicePlan sp =
          slicing::plan_view_slices(box, in.camera, in.matrices.clip, s.slices, s.sample_distance_world);
      std::vector<double> offsets;
      for (double d : sp.depths) offsets.push_back(d + glm::dot(sp.eye, sp.axis));
      const slicing::SliceTriangles t = slicing::triangulate_planes(in.draw_region, sp.axis, offsets);
      plan.slices = int(sp.depths.size());
      plan.slices_drawn = nonzero(t.count, t.count.size());
      plan.eye_draws = plan.slices_drawn > 0 ? 1 : 0;  // one draw for every slice (back to front)
      vertex_count = t.vertices.size();
      eye_front_to_back = true;  // in chunks, when terminating
      eye_spacing = sp.spacing_world;
      eye_axis = sp.axis;
      break;
    }
    case Technique::AxisAligned: {
      const VkExtent3D e = in.volume.image().extent();
      const slicing::AxisSlicePlan ap = slicing::plan_axis_slices(
          box, glm::ivec3(int(e.width), int(e.height), int(e.depth)), in.camera.view_dir(), s.slices,
          s.sample_distance_world);
      plan.slices = plan.slices_drawn = int(ap.slices.size());  // drawn over the whole box
      plan.eye_draws = plan.slices > 0 ? 1 : 0;
      vertex_count = 6 * ap.slices.size();
      break;
    }
    case Technique::HalfAngle:
    case Technique::Translucent: {
      const Light& light = in.lights[0];
      const glm::dvec3 light_dir = slicing::light_travel_direction(light, box);
      const slicing::HalfAngleSlicing hp =
          slicing::plan_half_angle_slices(box, in.camera.view_dir(), light_dir, s.slices, s.sample_distance_world);
      const slicing::SliceTriangles t = slicing::triangulate_planes(in.draw_region, hp.axis, hp.offsets);
      plan.slices = int(hp.offsets.size());
      plan.slices_drawn = nonzero(t.count, t.count.size());
      vertex_count = t.vertices.size();
      eye_front_to_back = hp.eye_front_to_back;
      eye_spacing = hp.spacing_world;
      eye_axis = hp.axis;  // offsets increase along it, the eye's order when front to back
      const std::size_t before_last = hp.offsets.empty() ? 0 : hp.offsets.size() - 1;
      if (plan.technique == Technique::HalfAngle) {
        plan.eye_draws = plan.slices_drawn;
        if (plan.light_passes) {
          // Grown by a light texel, as half_angle.cpp draws them.
          const double texel = 1.5 * box.diagonal() / double(std::min(light_w, light_h));
          const slicing::SliceTriangles lt = slicing::triangulate_planes(in.draw_region.grown(texel), hp.axis, hp.offsets);
          plan.light_draws = nonzero(lt.count, before_last);
          vertex_count += lt.vertices.size();
        }
      } else {
        plan.eye_draws = plan.slices;                       // every slice opens its scope
        plan.light_draws = plan.light_passes ? int(before_last) : 0;  // full-screen
      }
      break;
    }
  }
  plan.light_passes_per_slice = plan.light_draws > 0 ? 1 : 0;

  // Early ray termination. Whether it runs is a cost question only (a stopped pixel is within the
  // stated bound either way). First whether any ray can saturate at all: the densest material
  // along the longest path through the drawn box, plus a few slices' paths for perspective and
  // half-angle obliquity. Then whether enough of the eye work lies behind the saturation points to
  // pay for the saturation passes (termination_estimate.h).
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
  else if (in.termination_mask == VK_FORMAT_UNDEFINED) why = "the device has no stencil attachment format";
  else if (plan.slices_drawn == 0) why = "no slice is drawn";
  else if (max_depth < needed_depth)
    why = "no ray reaches alpha " + threshold + ": optical depth at most " + short_number(max_depth);
  const int interval = saturation_interval(plan.technique);
  if (why.empty() && plan.slices_drawn <= interval)
    why = "at most " + std::to_string(interval) + " drawn slices: no saturation pass would run";
  std::string predicted;  // what the estimate says, when it decided
  if (why.empty() && in.force_early_termination) {
    predicted = "forced on (EngineTuning::force_early_termination)";
  } else if (why.empty() && in.coarse) {
    const EyeSlicing slicing{in.matrices, in.camera.view_dir(), eye_axis, eye_spacing, in.draw_region.box,
                             s.width, s.height, plan.slices_drawn, interval};
    const TerminationEstimate e = estimate_termination(*in.coarse, in.table, slicing, needed_depth, lit);
    predicted = "predicted " + percent(e.saved_fraction()) + " of eye fragments past alpha " + threshold + " (" +
                percent(e.saturated_rays) + " of covered rays saturate)";
    if (!e.pays())
      why = predicted + ": " + std::to_string(e.saturation_passes) + " saturation passes would cost more";
  }
  plan.early_termination = why.empty();
  if (plan.early_termination) {
    why = (predicted.empty() ? "pixels stop at alpha " + threshold : predicted) + "; a saturation pass every " +
          std::to_string(interval) + " drawn slices";
    // View-aligned slices then composite front to back, one draw per chunk.
    if (plan.technique == Technique::ViewAligned)
      plan.eye_draws = (plan.slices_drawn + interval - 1) / interval;
  }
  plan.terms.push_back({"early termination", plan.early_termination, why});

  // Buffers.
  const VkExtent3D ve = in.volume.image().extent();
  const VkFormat vf = in.volume.image().format();
  plan.buffers.push_back(image_buffer("volume", vf, int(ve.width), int(ve.height), int(ve.depth)));
  if (plan.technique == Technique::AxisAligned)
    plan.buffers.push_back(image_buffer("axis slice stacks", vf, int(ve.width), int(ve.height), int(ve.depth), 3));
  const int table_size = int(in.table.entries.size());
  plan.buffers.push_back(image_buffer("transfer table", VK_FORMAT_R32G32B32A32_SFLOAT, table_size, 1));
  const VkFormat eye = eye_format(s.precision);
  plan.buffers.push_back(image_buffer("eye buffer", eye, s.width, s.height));
  plan.buffers.push_back(image_buffer("eye readback", eye, s.width, s.height));
  if (plan.early_termination)
    plan.buffers.push_back(image_buffer("termination mask", in.termination_mask, s.width, s.height));
  if (plan.technique == Technique::HalfAngle)
    plan.buffers.push_back(image_buffer("light buffer", light_format(s.precision), light_w, light_h));
  if (plan.technique == Technique::Translucent) {
    plan.buffers.push_back(
        image_buffer("translucency light buffers", translucent_light_format(s.precision), light_w, light_h, 1, 2));
    plan.buffers.push_back(image_buffer("indirect extinction table", VK_FORMAT_R32G32B32A32_SFLOAT, table_size, 1));
    if (plan.surface_shading)
      plan.buffers.push_back(image_buffer("gradient volume", VK_FORMAT_R32G32B32A32_SFLOAT, int(ve.width),
                                          int(ve.height), int(ve.depth)));
  }
  PlanBuffer vertices;
  vertices.name = "slice vertices";
  vertices.format = "R32G32B32_SFLOAT";
  vertices.width = int(vertex_count);
  vertices.bytes = vertex_count * 12;
  plan.buffers.push_back(vertices);
  for (const PlanBuffer& b : plan.buffers) plan.device_bytes += b.bytes;
  return plan;
}

}  // namespace vkvol::render
