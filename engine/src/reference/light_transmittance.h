// Transmittance from a light to every point of the volume, for the single-scattering reference.
//
// T(p) = exp(−∫ σ ds) along the segment from p towards the light. It is tabulated in the light's
// own frame: a square bundle of rays (parallel for a directional light, diverging from a point
// light) covers the volume's bounding sphere, and each ray accumulates optical depth by the
// midpoint rule with a fine step. A lookup interpolates trilinearly in (ray u, ray v, distance).
// Marching each ray once costs rays × steps instead of points × steps; the errors are second
// order in the step and the ray spacing, and the reference tests check that refining both changes
// the image by far less than the bounds the GPU tests assert.
//
// Storage is sparse: T changes only where σ > 0, so each ray keeps runs of steps ("spans") and is
// constant between them, and the march skips the bricks whose majorant is 0. A thin shell in empty
// space then costs its crossings, not the bundle's length, which is what lets the ray spacing
// follow the voxels and pixels (rays_for) instead of a fixed 192².
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "reference/majorant_grid.h"
#include "reference/medium_region.h"
#include "vkvol/light.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol::reference {

class TransmittanceGrid {
 public:
  // The fewest rays per side that sample kRaysPerFinest times finer than the smaller of a voxel
  // and `pixel_world` (the eye's pixel at the volume, 0 to ignore), never fewer than the former
  // fixed 192, within kMaxStoredValues for the medium the majorants say is there. Two per voxel:
  // interpolating across a soft shadow edge (below kEdgeSpread, so not marched) converges at
  // first order in the spacing. `finer` > 1 asks for that many times more rays per side (a
  // refined reference), the floor too, within the same budget.
  static constexpr int kMinRays = 192, kMaxRays = 4096;
  static constexpr double kRaysPerFinest = 2.0;
  static constexpr double kEdgeSpread = 0.05;
  static constexpr double kMaxStoredValues = double(1 << 27);  // 512 MiB of floats
  static int rays_for(const Volume& volume, const MajorantGrid& majorants, const Light& light, double pixel_world,
                      double step_world, double finer = 1.0);

  static TransmittanceGrid build(const Volume& volume, const TransferTable& table, const MediumRegion& region,
                                 const MajorantGrid& majorants, const Light& light, int rays_per_side,
                                 double step_world, int threads);
  // T at a world point: the table's trilinear interpolation, or, across a shadow edge (the four
  // rays around the point differ by more than kEdgeSpread), a march from the point itself.
  // Interpolating across an edge converges only at first order in the ray spacing (on voxel-thin
  // bars the table alone leaves the image 1.6 % off its refinement at 192² rays and 0.76 % at two
  // rays per voxel); marching there leaves it 0.08 % off (light_grid_test.cpp).
  double at(glm::dvec3 world) const;
  double table_at(glm::dvec3 world) const;  // the interpolation alone, edges included (tests)
  int rays_per_side() const { return rays_; }
  std::size_t stored_values() const;

 private:
  // Steps [first, first + count) of one ray, stored at values[offset...]; after a span, up to the
  // next, T keeps its last value, and before the first it is 1.
  struct Span {
    int first, count;
    std::uint32_t offset;
  };
  struct Row {                              // the rays of one v
    std::vector<std::uint32_t> ray_spans;   // ray u's spans: spans[ray_spans[u] .. ray_spans[u + 1])
    std::vector<Span> spans;
    std::vector<float> values;
  };
  // T of ray (u, v) at steps k0 and k1 (k0 or k0 + 1), one search for both.
  void values(int u, int v, int k0, int k1, double& t0, double& t1) const;

  // Continuous (u, v, t) grid coordinates of a world point; false if outside the bundle.
  bool grid_coordinates(glm::dvec3 world, glm::dvec3& uvt) const;
  // NaN where refuse_edges and the rays around the point differ by more than kEdgeSpread.
  double interpolate(glm::dvec3 uvt, bool refuse_edges) const;
  // Marching from the point itself (midpoint rule, the table's step, empty bricks skipped).
  double march(glm::dvec3 world) const;

  const Volume* volume_ = nullptr;  // outlives the grid (the caller's)
  TransferTable table_;             // a copy: the grid outlives the setup that baked it
  MediumRegion region_;
  MajorantGrid majorants_;
  Light light_;
  double step_ = 0.0;
  glm::dvec3 origin_{0.0};       // directional: corner of the ray plane; point: the light
  glm::dvec3 axis_{0.0}, e1_{0.0}, e2_{0.0};
  double half_width_ = 1.0;      // directional: world half-width; point: half-width in tan units
  int rays_ = 0, steps_ = 0;
  std::vector<Row> rows_;        // [v]
};

// Optical depth from `p` towards the light through the region, by the midpoint rule with step `h`
// (steps across a sharp transfer function split, reference/sharp_steps.h).
double optical_depth_to_light(const Volume& volume, const TransferTable& table, const MediumRegion& region,
                              const Light& light, glm::dvec3 p, double h);

}  // namespace vkvol::reference
