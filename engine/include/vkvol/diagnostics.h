// Switches and probes for measuring the engine itself (`vkvol bench`, tests): its optimisations
// turned off one by one, the device's fragment-throughput ceiling, the translucency light buffer.
// Not needed to render; kept apart from engine.h so the rendering API stays small.
#pragma once

#include "vkvol/camera.h"
#include "vkvol/engine.h"
#include "vkvol/image.h"
#include "vkvol/render_settings.h"
#include "vkvol/result.h"

namespace vkvol {

// The engine's optimisations; every one is on by default.
struct EngineTuning {
  bool tight_bounds = true;  // clip slices to the bounds of data the transfer function makes visible
  // ... and each slice further to the convex hull of the visible 16³ bricks it cuts (needs tight_bounds)
  bool brick_skipping = true;
  bool pass_timing = false;  // timestamps around every pass; costs a device wait per pass
  bool prune = true;         // drop the terms, passes and buffers the scene cannot use (RenderPlan)
  // Submit the previous frame's command buffer again when nothing it was recorded from changed.
  bool replay = true;
  // Stop pixels whose alpha reached RenderSettings::termination_opacity (front-to-back eye passes)
  // where the plan predicts the saving outweighs the saturation passes (RenderPlan's term says).
  bool early_termination = true;
  // ... wherever it can run, skipping the prediction (tests of the terminated image)
  bool force_early_termination = false;

  bool operator==(const EngineTuning&) const = default;
};

void set_tuning(Engine& engine, const EngineTuning& tuning);
const EngineTuning& tuning(const Engine& engine);

// Reduced fragment shaders over the view-aligned slices, for the device's throughput ceiling.
enum class ProbeShader {
  Trivial,      // a constant colour: rasterization and blending only
  VolumeFetch,  // one trilinear volume fetch, no transfer table or light lookup
};

// Draws the view-aligned slices `settings` asks for (whole box, no tight bounds) with a reduced
// shader into the eye buffer and reports their time and fragments; the image is discarded.
Result<RenderStats> render_probe(Engine& engine, ProbeShader shader, const Camera& camera,
                                 const RenderSettings& settings);

// The translucency light buffer after the last light pass of the last translucent render, as
// (indirect transmittance r, g, b, direct transmittance), or with the physical indirect model
// (marched fluence φ_m r, g, b, direct transmittance).
Result<Image> read_light_buffer(Engine& engine);

}  // namespace vkvol
