// Transmittance from a light to every point of the volume, for the single-scattering reference.
//
// T(p) = exp(−∫ σ ds) along the segment from p towards the light. It is tabulated in the light's
// own frame: a square bundle of rays (parallel for a directional light, diverging from a point
// light) covers the volume's bounding sphere, and each ray accumulates optical depth by the
// midpoint rule with a fine step, storing T at every step. A lookup interpolates trilinearly in
// (ray u, ray v, distance). Marching each ray once costs rays × steps instead of points × steps;
// the errors are second order in the step and the ray spacing, and the reference tests check that
// refining both changes the image by far less than the bounds the GPU tests assert.
#pragma once

#include <glm/glm.hpp>

#include <vector>

#include "reference/medium_region.h"
#include "vkvol/light.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol::reference {

class TransmittanceGrid {
 public:
  static TransmittanceGrid build(const Volume& volume, const TransferTable& table, const MediumRegion& region,
                                 const Light& light, int rays_per_side, double step_world, int threads);
  double at(glm::dvec3 world) const;

 private:
  // Continuous (u, v, t) grid coordinates of a world point; false if outside the bundle.
  bool grid_coordinates(glm::dvec3 world, glm::dvec3& uvt) const;
  double march(glm::dvec3 world) const;  // fallback outside the bundle (point light behind itself)

  const Volume* volume_ = nullptr;  // outlives the grid (the caller's)
  TransferTable table_;             // a copy: the grid outlives the setup that baked it
  MediumRegion region_;
  Light light_;
  double step_ = 0.0;
  glm::dvec3 origin_{0.0};       // directional: corner of the ray plane; point: the light
  glm::dvec3 axis_{0.0}, e1_{0.0}, e2_{0.0};
  double half_width_ = 1.0;      // directional: world half-width; point: half-width in tan units
  int rays_ = 0, steps_ = 0;
  std::vector<float> values_;    // [v][u][k]
};

// Optical depth from `p` towards the light through the region, by the midpoint rule with step `h`.
double optical_depth_to_light(const Volume& volume, const TransferTable& table, const MediumRegion& region,
                              const Light& light, glm::dvec3 p, double h);

}  // namespace vkvol::reference
