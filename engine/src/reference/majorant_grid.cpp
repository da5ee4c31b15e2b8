#include "reference/majorant_grid.h"

#include <limits>

#include "scene/voxel_rows.h"

namespace vkvol::reference {

namespace {

// The largest σ of the table over data values [lo, hi].
double largest_sigma(const TransferTable& table, double lo, double hi) {
  const int n = int(table.entries.size());
  const double u_lo = table.to_unit(lo), u_hi = table.to_unit(hi);
  double best = 0.0;
  if (std::isnan(u_lo) || std::isnan(u_hi)) {
    for (const glm::vec4& e : table.entries) best = std::max(best, double(e.a));
    return best;
  }
  best = std::max(table.lookup(lo).a, table.lookup(hi).a);
  const double scale = double(n - 1);
  const int first = int(std::ceil(std::clamp(u_lo, 0.0, 1.0) * scale));
  const int last = int(std::floor(std::clamp(u_hi, 0.0, 1.0) * scale));
  for (int i = std::max(first, 0); i <= std::min(last, n - 1); ++i) best = std::max(best, double(table.entries[i].a));
  return best;
}

}  // namespace

MajorantGrid MajorantGrid::build(const Volume& volume, const TransferTable& table) {
  const slicing::BrickRanges ranges = slicing::compute_brick_ranges(VoxelRows(VolumeView(volume)));
  MajorantGrid grid;
  grid.dims_ = ranges.dims;
  grid.origin_ = volume.origin();
  // A brick spans kBrick cells; an axis with one voxel has one brick of zero width, which a ray
  // inside the box never leaves (any positive width does).
  grid.brick_world_ = glm::max(volume.spacing() * double(slicing::BrickRanges::kBrick), glm::dvec3(1e-300));
  grid.sigma_max_.resize(ranges.min.size());
  for (std::size_t b = 0; b < ranges.min.size(); ++b) {
    grid.sigma_max_[b] = largest_sigma(table, ranges.min[b], ranges.max[b]);
    grid.largest_ = std::max(grid.largest_, grid.sigma_max_[b]);
  }
  return grid;
}

double MajorantGrid::occupied_volume() const {
  const auto occupied = std::count_if(sigma_max_.begin(), sigma_max_.end(), [](double s) { return s > 0.0; });
  return double(occupied) * brick_world_.x * brick_world_.y * brick_world_.z;
}

}  // namespace vkvol::reference
