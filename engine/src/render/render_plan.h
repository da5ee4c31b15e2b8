// The render plan: what a frame records, derived from the scene before recording. Pruning drops
// every term that is exactly zero for the scene, so the pruned image is the full model's (up to
// float rounding where a different path records: see render_plan.cpp):
//   - surface shading (and its gradient volume) only when S can be > 0 and the light reaches it;
//   - the indirect light (two ping-pong buffers, full-screen light passes) only when some
//     transport colour differs from 1 − α or the blur angle is > 0; otherwise translucency is
//     half-angle slicing (max(T_d, T_i) = T_d when τ_i = σ and nothing blurs) and records as
//     such at 32f;
//   - light passes only when the light carries energy: with zero radiance every eye sample's
//     colour is 0 whatever the light buffer holds, and its alpha does not read the buffer.
#pragma once

#include <span>

#include "render/termination_estimate.h"
#include "render/volume_texture.h"
#include "slicing/slice_region.h"
#include "vkvol/camera.h"
#include "vkvol/engine.h"
#include "vkvol/light.h"
#include "vkvol/render_settings.h"
#include "vkvol/transfer_function.h"

namespace vkvol::render {

struct PlanInputs {
  const TransferFunction& tf;
  const TransferTable& table;  // baked over the volume's range
  std::span<const Light> lights;
  const RenderSettings& settings;
  const Camera& camera;
  const CameraMatrices& matrices;
  VolumeTexture& volume;
  slicing::SliceRegion draw_region;  // tight proxy geometry and visible bricks (the volume's box when off)
  bool prune = true;
  bool early_termination = true;                       // EngineTuning::early_termination
  VkFormat termination_mask = VK_FORMAT_UNDEFINED;     // the device's stencil format (none: off)
  // For the estimate of whether termination pays; none (or force_early_termination): on wherever
  // it can run.
  const CoarseVolume* coarse = nullptr;
  bool force_early_termination = false;  // EngineTuning::force_early_termination
};

// A light that delivers nothing: zero intensity or a black colour.
bool light_is_dark(const Light& light);
// Every entry's indirect extinction equals its direct σ (within 1e-6 relative) in all channels.
bool indirect_equals_direct(const TransferTable& table);

// Fails (InvalidArgument) where the technique cannot run, e.g. a lit technique without exactly
// one light.
Result<RenderPlan> derive_plan(const PlanInputs& in);

}  // namespace vkvol::render
