// Majorants for the path tracer: per brick of the engine's brick grid (slicing/data_bounds.h) the
// largest extinction any sample inside the brick can take. Delta and ratio tracking draw tentative
// collisions at that rate, so empty bricks cost one step and dense ones need no global bound.
//
// Exactness: a trilinear sample inside a brick lies between the smallest and largest of its
// corner voxels (BrickRanges), and the table is piecewise linear in the value, so its largest σ
// over that range is at an end or at a table entry in between.
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "slicing/data_bounds.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol::reference {

class MajorantGrid {
 public:
  static MajorantGrid build(const Volume& volume, const TransferTable& table);

  // Calls segment(t_enter, t_exit, sigma_max) for the bricks the ray origin + t·direction crosses
  // over [t0, t1], in order, while it returns true. The ray must lie inside the volume's box there.
  template <class Segment>
  void traverse(glm::dvec3 origin, glm::dvec3 direction, double t0, double t1, Segment segment) const;

  double largest() const { return largest_; }
  // World volume of the bricks with a positive majorant: an upper bound on where the medium is.
  double occupied_volume() const;

 private:
  glm::ivec3 dims_{0};
  glm::dvec3 origin_{0.0}, brick_world_{1.0};  // brick (i, j, k) starts at origin_ + (i, j, k)·brick_world_
  std::vector<double> sigma_max_;               // x fastest
  double largest_ = 0.0;
};

template <class Segment>
void MajorantGrid::traverse(glm::dvec3 origin, glm::dvec3 direction, double t0, double t1, Segment segment) const {
  if (!(t0 < t1)) return;
  // Amanatides–Woo in brick units.
  const glm::dvec3 q0 = (origin + t0 * direction - origin_) / brick_world_;
  const glm::dvec3 dq = direction / brick_world_;
  glm::ivec3 cell, step;
  glm::dvec3 t_next, t_delta;
  for (int a = 0; a < 3; ++a) {
    cell[a] = std::clamp(int(std::floor(q0[a])), 0, dims_[a] - 1);
    if (dq[a] > 0.0) {
      step[a] = 1;
      t_delta[a] = 1.0 / dq[a];
      t_next[a] = t0 + (double(cell[a] + 1) - q0[a]) / dq[a];
    } else if (dq[a] < 0.0) {
      step[a] = -1;
      t_delta[a] = -1.0 / dq[a];
      t_next[a] = t0 + (double(cell[a]) - q0[a]) / dq[a];
    } else {
      step[a] = 0;
      t_delta[a] = t_next[a] = INFINITY;
    }
  }
  double t = t0;
  while (t < t1) {
    const int a = t_next.x < t_next.y ? (t_next.x < t_next.z ? 0 : 2) : (t_next.y < t_next.z ? 1 : 2);
    const double t_exit = std::min(std::max(t_next[a], t), t1);
    const std::size_t index = (std::size_t(cell.z) * std::size_t(dims_.y) + std::size_t(cell.y)) * std::size_t(dims_.x) +
                              std::size_t(cell.x);
    if (t_exit > t && !segment(t, t_exit, sigma_max_[index])) return;
    t = t_exit;
    // Rounding may step past the grid before t1: the last brick then covers the rest.
    const int next = cell[a] + step[a];
    if (next < 0 || next >= dims_[a]) {
      if (t < t1) segment(t, t1, sigma_max_[index]);
      return;
    }
    cell[a] = next;
    t_next[a] += t_delta[a];
  }
}

}  // namespace vkvol::reference
