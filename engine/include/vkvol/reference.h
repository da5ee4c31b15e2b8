// CPU reference renderer in double precision of the same optical model as the GPU techniques:
// same transfer table semantics, trilinear reconstruction, opacity per reference length. It ray
// marches each pixel with a fine step; its own error falls as O(step) and is checked in tests.
#pragma once

#include "vkvol/camera.h"
#include "vkvol/image.h"
#include "vkvol/render_settings.h"
#include "vkvol/result.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol {

struct ReferenceOptions {
  double step_world = 0.0;  // 0: a quarter of the smallest voxel spacing
  int threads = 0;          // 0: all hardware threads
};

// Emission–absorption: I = I_B·T(0) + ∫ T(s) σ(s) c(s) ds, with per-step α = 1 − exp(−σ·h).
Result<Image> render_reference(const Volume& volume, const TransferFunction& tf,
                               const Camera& camera, const RenderSettings& settings,
                               const ReferenceOptions& options = {});

}  // namespace vkvol
