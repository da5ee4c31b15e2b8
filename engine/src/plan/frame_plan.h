// The frame plan: everything a frame draws, derived from the scene on the CPU before recording,
// and the one source every consumer reads. The techniques record exactly this (slices, polygons,
// passes, light view, termination schedule, resources) and compute none of it; `--explain` and
// Engine::plan report it. Deriving it needs no device: the volume enters as plain data.
//
// Pruning drops every term that is exactly zero for the scene, so the pruned image is the full
// model's (up to float rounding where a different path records: derive_plan.cpp):
//   - surface shading (and its gradient volume) only when S can be > 0 and the light reaches it;
//   - the indirect light (two ping-pong buffers, full-screen light passes) only when some
//     transport colour differs from 1 − α or the blur angle is > 0; otherwise translucency is
//     half-angle slicing (max(T_d, T_i) = T_d when τ_i = σ and nothing blurs) and records as
//     such at 32f;
//   - light passes only when the light carries energy: with zero radiance every eye sample's
//     colour is 0 whatever the light buffer holds, and its alpha does not read the buffer.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "plan/termination_estimate.h"
#include "plan/texel_format.h"
#include "slicing/axis_slices.h"
#include "slicing/data_bounds.h"
#include "slicing/half_angle.h"
#include "slicing/screen_rect.h"
#include "slicing/slice_region.h"
#include "slicing/view_slices.h"
#include "vkvol/camera.h"
#include "vkvol/light.h"
#include "vkvol/render_plan.h"
#include "vkvol/render_settings.h"
#include "vkvol/transfer_function.h"

namespace vkvol::plan {

// What the plan needs of the volume: where it is and how it is stored.
struct VolumeDesc {
  Box bounds;
  glm::ivec3 dims{0};
  TexelFormat format = TexelFormat::R32Float;
};
// With the texture format the view's type prefers (the device may fall back: VolumeTexture).
VolumeDesc describe(const VolumeView& volume);

// The device resources a frame uses. Each role appears at most once in FramePlan::resources.
enum class Resource {
  Volume, AxisStacks, TransferTable, EyeBuffer, EyeReadback, TerminationMask, LightBuffer,
  TranslucencyLightBuffers, IndirectTable, GradientVolume, PreintegratedTable, SliceVertices, LightHistory,
  LightSamples, LightSamplesSlice,
};
struct ResourceNeed {
  Resource role;
  std::string name;  // as --explain prints it
  TexelFormat format;
  int width = 0, height = 1, depth = 1, count = 1;
  std::uint64_t bytes() const;
};

// The light's side of a lit frame.
struct LightView {
  int width = 0, height = 0;        // light buffer extent (RenderSettings, else the image size)
  CameraMatrices matrices{};        // the light's view of the volume (slicing::light_matrices)
  glm::dvec3 direction{0, -1, 0};   // the direction light travels through the volume
  // The light polygons (half-angle) or the box light passes attenuate in (translucency) are the
  // eye's grown by this (a light texel), so silhouette texels are attenuated too (half_angle.cpp).
  double grow_world = 0.0;
  // Translucency: world size of a light texel, the blur's variance per slice in texels², and the
  // light-buffer texels light passes may change (the light's view of the drawn box grown by four
  // standard deviations of the total blur and two texels).
  double texel_world = 0.0;
  double blur_variance_texels = 0.0;
  slicing::PixelRect region;
  // The blur's five taps: the outer four at ±offset texels with this weight each (0: no blur),
  // the centre 1 − 4·weight; per-axis variance 2·weight·offset² = blur_variance_texels.
  int blur_tap_offset = 0;
  double blur_tap_weight = 0.0;
  // The physical model's wide blurs: the outer taps at ±distance (fractional, filtered between
  // the two texels around it), weight 0.2 once the variance passes 0.4 texels², so the taps do
  // not step on a lattice of whole offsets; blur_tap_offset is then ⌈distance⌉, the blur's reach.
  // Per-axis variance 2·weight·(distance² + f(1 − f)), f = frac(distance).
  double blur_tap_distance = 0.0;
  // Per light pass, the texels it draws: what passes up to it can have changed (translucent.cpp).
  std::vector<slicing::PixelRect> pass_rects;
  // Per light pass, the part of its rectangle where a texel's light ray can meet its slice inside
  // the grown box: only there does it sample the medium; around it the pass only blurs.
  std::vector<slicing::PixelRect> pass_footprints;
};

// Early ray termination's schedule.
struct TerminationSchedule {
  int interval = 1;          // drawn eye passes between saturation passes
  float threshold = 1.0f;    // alpha compared in the shader (termination_threshold)
  slicing::PixelRect footprint;  // the saturation pass's rectangle: the drawn box on screen
};

struct FramePlan {
  RenderPlan report;  // what --explain prints: the terms, counts and the buffers of `resources`

  Technique technique = Technique::ViewAligned;  // the path that records
  bool light_passes = false, surface_shading = false, indirect_light = false;
  bool preintegrated = false;  // slabs classified from the pre-integrated table (two samples each)

  // The slice stack, in the form of the recording technique.
  slicing::SlicePlan view;               // view-aligned: planes back to front
  slicing::HalfAngleSlicing half_angle;  // lit: planes front to back for the light
  slicing::AxisSlicePlan axis;           // axis-aligned
  // The eye polygons, one range per slice in the stack's order (view-aligned: back to front);
  // half-angle's light polygons (grown); translucency draws its light passes full-screen.
  slicing::SliceTriangles eye, light;
  LightView light_view;
  std::optional<TerminationSchedule> termination;
  Box draw_box;                   // the tight box the polygons are clipped to (and the crop box)
  std::vector<ClipPlane> clips;   // RenderSettings::clip_half_spaces: what every pass keeps
  // A brick of a larger volume (vkvol/bricks.h): the frame draws the whole volume's slices and
  // keeps the samples in this half-open box (min <= p < max; infinite sides on the volume's faces).
  std::optional<Box> brick;
  // Where a brick's samples can fall: its box (within the volume's, grown for the light passes)
  // projected to the eye image and to the light buffer; its draws are scissored to these.
  slicing::PixelRect brick_eye_rect, brick_light_rect;
  // The slices that meet the brick (grown by the light passes' margin), first and count.
  // Half-angle: the layers of its light history, brick_light_rect being the history's texels.
  // Translucency: the slices its eye passes draw; brick_light_rect holds the texels whose light
  // samples it can own.
  int brick_first_slice = 0, brick_slice_count = 0;
  // A brick's light passes alone. Half-angle: the last slice's too, so the light buffer ends
  // holding the light leaving the brick (its transmittance map, vkvol/bricks.h); translucency:
  // none, it writes its light samples (vkvol/bricks.h).
  bool light_only = false;
  // A brick's light history (vkvol/bricks.h): a half-angle light-only frame records, before
  // every slice's light pass, the light at the texels that pass takes; an eye frame reads its
  // light from the history instead and draws no light passes. Translucency: every frame of a
  // brick but its light-only one reads the bricks' light samples in its light passes.
  bool record_history = false, light_from_history = false;
  int slices = 0;                 // planned
  double slice_spacing_world = 0.0;
  double fragments = 0.0;         // estimated shaded fragments, eye and light passes together
  std::vector<ResourceNeed> resources;

  const ResourceNeed* resource(Resource role) const;
};

struct PlanInputs {
  const TransferFunction& tf;
  const TransferTable& table;  // baked over the volume's range
  std::span<const Light> lights;
  const RenderSettings& settings;
  const Camera& camera;
  const CameraMatrices& matrices;
  VolumeDesc volume;
  slicing::SliceRegion draw_region;  // tight proxy geometry and visible bricks (the volume's box when off)
  // The tight box's account, for its term: null when tight bounds are off.
  const slicing::DataBounds* bounds = nullptr;
  bool brick_skipping = true;  // EngineTuning::brick_skipping
  bool prune = true;
  bool early_termination = true;                         // EngineTuning::early_termination
  std::optional<TexelFormat> termination_mask;           // the device's stencil format (none: off)
  // For the estimate of whether termination pays; none (or force_early_termination): on wherever
  // it can run.
  const CoarseVolume* coarse = nullptr;
  bool force_early_termination = false;  // EngineTuning::force_early_termination
  // Why the buffers have settings.precision when it was chosen for the frame (Precision::Auto);
  // empty when the caller named it.
  std::string precision_choice;
  // Why the light buffer has settings' size when the engine chose it (supersampling sizes it
  // from the output before the image is scaled); empty: light_buffer_size() says.
  std::string light_buffer_choice;
  // A brick of `volume` (the whole one): the samples the frame keeps, and whether it records only
  // the light passes (FramePlan::brick, light_only).
  std::optional<Box> brick;
  bool light_only = false;
};

// Precision::Auto made concrete (the rule is at Precision's declaration): `settings` with a named
// precision, and the reason the plan reports. Other precisions pass through with no reason.
struct PrecisionChoice {
  RenderSettings settings;
  std::string reason;
  std::string light_buffer_reason;  // set where the engine fixed the light buffer's size
};
PrecisionChoice choose_precision(const RenderSettings& settings, bool cpu_device, const Box& box);

// A light that delivers nothing: zero intensity or a black colour.
bool light_is_dark(const Light& light);
// Every entry's indirect extinction equals its direct σ (within 1e-6 relative) in all channels.
bool indirect_equals_direct(const TransferTable& table);
// Drawn eye passes between saturation passes (docs/MODEL.md): view-aligned shades slices in bulk,
// the lit techniques open a scope per slice.
int saturation_interval(Technique technique);
// The threshold as the shaders compare it: the smallest float ≥ `opacity`, so a stopped pixel's
// alpha is never below the threshold the bound is stated for.
float termination_threshold(double opacity);
// Per-slice variance of translucency's indirect blur, in world units² per axis. Distance rule:
// Gaussian variance grows linearly with distance, σ_blur(D) = D·tan(θ/2) at the reference
// distance D, so one slice adds D·tan²(θ/2)·Δ, independent of how the distance is cut into
// slices. Per-slice rule (Kniss 2002): a fixed disk of radius D·tan(θ/2) every slice, variance
// r²/4 per axis.
double blur_variance_per_slice(const IndirectLight& indirect, double light_path);

// The light buffer of a lit technique: the settings' size where given; else the image's, raised
// so a texel is no wider than a voxel across the light's view of the volume (a buffer coarser
// than the data blurs its shadows, most visibly of thin structures), but to at most twice the
// image's side (what the eye cannot resolve the light need not). `why` says which.
struct LightBufferSize {
  int width = 0, height = 0;
  std::string why;
};
LightBufferSize light_buffer_size(const RenderSettings& settings, const VolumeDesc& volume, const Light& light);
// The world width the light's view spans: the bounding sphere's diameter (with 1 % margin) for a
// directional light, the box's diagonal for a point light (slicing::light_matrices).
double light_view_extent(const Light& light, const Box& box);

// Fails (InvalidArgument) where the technique cannot run, e.g. a lit technique without exactly
// one light.
Result<FramePlan> derive_plan(const PlanInputs& in);

}  // namespace vkvol::plan
