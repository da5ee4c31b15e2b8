// CPU reference renderer in double precision of the same optical model as the GPU techniques:
// same transfer table semantics, trilinear reconstruction, opacity per reference length. It ray
// marches each pixel with a fine step; its own error falls as O(step) and is checked in tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

#include "vkvol/camera.h"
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
  // step) — see reference/light_transmittance.h. 0 follows the data: rays no farther apart than a
  // voxel or the image's pixel at the volume, whichever is finer, at least 192 and within a memory
  // budget (translucency's dense light field takes 192).
  double light_step_world = 0.0;
  int light_rays = 0;
  // Each level halves the eye and light steps and doubles the light rays per side, explicit or
  // automatic (within the memory budget; translucency keeps its rays): the finer reference a
  // convergence check compares with, from the same options.
  int refinement = 0;
  // Called once the light's table is built, with its rays per side and the values it stores.
  std::function<void(int light_rays, std::size_t stored_values)> on_light_grid;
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

namespace vkvol {

// Multiple scattering, the truth the translucency model approximates (docs/MODEL.md): the medium
// of the lit techniques — extinction σ from the table's opacity, single-scattering albedo from its
// colour (each channel in [0, 1]), the Henyey–Greenstein phase function with settings.phase_g, one
// directional or point light — with every order of scattering, by an unbiased Monte Carlo path
// tracer: delta tracking against per-brick majorants, next-event estimation to the light by ratio
// tracking, Russian roulette. Same camera, pixel centres, box and clip half-spaces as
// render_reference, so with max_depth = 1 it estimates exactly what the half-angle reference
// computes. The surface/volume shading mix is not a phase function and is refused.
struct MultipleScatteringOptions {
  int samples_per_pixel = 64;  // split into two independent halves for the noise estimate; >= 2
  int max_depth = 0;           // scattering events per path; 0: unlimited
  std::uint64_t seed = 1;      // every pixel's samples follow from (seed, pixel), not from threads
  int threads = 0;             // 0: all hardware threads
  std::function<void(int rows_done, int rows)> on_progress;
};

struct MultipleScatteringImage {
  Image image;         // the mean of all samples, premultiplied over the background
  Image halves[2];     // the means of the even and of the odd samples
  // The estimated relative RMSE of `image` against its expectation, from the halves A and B:
  // sqrt(Σ(A − B)²/4 / Σ image²) over the RGB of all pixels (for equal halves).
  double relative_noise = 0.0;
};

Result<MultipleScatteringImage> render_multiple_scattering(const Volume& volume, const TransferFunction& tf,
                                                          const Camera& camera, std::span<const Light> lights,
                                                          const RenderSettings& settings,
                                                          const MultipleScatteringOptions& options = {});

}  // namespace vkvol
