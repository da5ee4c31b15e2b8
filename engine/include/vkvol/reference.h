// CPU reference renderer in double precision of the same optical model as the GPU techniques:
// same transfer table semantics, trilinear reconstruction, opacity per reference length. It ray
// marches each pixel with a fine step; its own error falls as O(step) and is checked in tests.
#pragma once

#include "vkvol/camera.h"
#include <functional>
#include <span>

#include "vkvol/image.h"
#include "vkvol/light.h"
#include "vkvol/render_settings.h"
#include "vkvol/result.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol {

struct ReferenceOptions {
  double step_world = 0.0;        // 0: a quarter of the smallest voxel spacing
  int threads = 0;                // 0: all hardware threads
  // Single scattering: transmittance to the light is tabulated along a square bundle of
  // `light_rays` × `light_rays` rays from the light, marched with `light_step_world` (0: the eye
  // step) — see reference/light_transmittance.h.
  double light_step_world = 0.0;
  int light_rays = 192;
  // Called as image rows finish, with the rows done and the rows in all, from one worker thread
  // at a time (the light's tables are built before the first row).
  std::function<void(int rows_done, int rows)> on_progress;
};

// The optical model of `settings.technique`:
//  - view- and axis-aligned: emission–absorption, I = I_B·T(0) + ∫ T(s) σ(s) c(s) ds;
//  - half-angle: single scattering of lights[0] (exactly one light),
//    I = I_B·T(0) + ∫ T(s) σ(s) c(s) p(θ) L T_light(s) ds (docs/MODEL.md).
// Per step α = 1 − exp(−σ·h), midpoint samples.
Result<Image> render_reference(const Volume& volume, const TransferFunction& tf, const Camera& camera,
                               std::span<const Light> lights, const RenderSettings& settings,
                               const ReferenceOptions& options = {});
inline Result<Image> render_reference(const Volume& volume, const TransferFunction& tf, const Camera& camera,
                                      const RenderSettings& settings, const ReferenceOptions& options = {}) {
  return render_reference(volume, tf, camera, {}, settings, options);
}

}  // namespace vkvol
