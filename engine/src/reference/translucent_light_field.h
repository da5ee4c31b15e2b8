// The light reaching every point of the volume under the translucency model, for the CPU
// reference: direct transmittance T_d = exp(−∫σ) and chromatic indirect transmittance T_i, which
// is attenuated by τ_i and spread by a Gaussian whose variance grows linearly with distance
// travelled (docs/MODEL.md). Directional lights only. With the physical model (scene/diffusion.h)
// the field holds the marched diffuse fluence φ_m per channel instead of T_i.
//
// It is computed in the light's frame, independently of the GPU's slices: a square grid of
// parallel rays covering the bounding sphere advances in fine steps along the light; at each step
// T_i is blurred with that step's variance (a separable kernel with exactly that variance) and both
// are attenuated at the step's midpoint. Values are stored per step and interpolated trilinearly.
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <vector>

#include "reference/medium_region.h"
#include "vkvol/light.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol::reference {

class TranslucentLightField {
 public:
  static TranslucentLightField build(const Volume& volume, const TransferTable& table, const MediumRegion& region,
                                     const IndirectLight& indirect, double phase_g, const Light& light,
                                     int rays_per_side, double step_world);
  // (T_i r, g, b, T_d), or for the physical model (φ_m r, g, b, T_d), at a world point; outside the
  // field what the light is before it meets the medium: (1,1,1,1), or (0,0,0,1).
  glm::dvec4 at(glm::dvec3 world) const;
  std::size_t stored_values() const { return 4 * values_.size(); }

 private:
  glm::dvec3 origin_{0.0}, axis_{0.0}, e1_{0.0}, e2_{0.0};
  double half_width_ = 1.0, step_ = 1.0;
  glm::dvec4 unlit_{1.0};
  int rays_ = 0, steps_ = 0;
  std::vector<glm::vec4> values_;  // [k][j][i]
};

}  // namespace vkvol::reference
