// Transmittance from a light to every point of the volume, for the single-scattering reference.
//
// T(p) = exp(−∫ σ ds) along the segment from p towards the light (to the box's exit for a
// directional light, to the light itself for a point light), integrated by the midpoint rule with
// a fine step at the nodes of a grid finer than the voxels, and trilinearly interpolated between
// nodes. Both errors are second order (step², node spacing²); the reference tests check that
// refining either changes the image by less than the bounds the GPU tests assert.
#pragma once

#include <glm/glm.hpp>

#include <vector>

#include "vkvol/light.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol::reference {

class TransmittanceGrid {
 public:
  // `nodes_per_voxel` ≥ 1 refines the grid; `step_world` is the march step towards the light.
  static TransmittanceGrid build(const Volume& volume, const TransferTable& table, const Light& light,
                                 double nodes_per_voxel, double step_world, int threads);
  double at(glm::dvec3 world) const;  // trilinear, clamped to the box

 private:
  glm::ivec3 nodes_{0};
  glm::dvec3 origin_{0.0}, spacing_{1.0};
  std::vector<double> values_;
};

// Optical depth from `p` towards the light, by the midpoint rule with step `h`.
double optical_depth_to_light(const Volume& volume, const TransferTable& table, const Light& light, glm::dvec3 p,
                              double h);

}  // namespace vkvol::reference
