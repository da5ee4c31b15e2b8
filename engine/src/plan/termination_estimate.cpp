#include "plan/termination_estimate.h"

#include <algorithm>
#include <cmath>

#include "slicing/screen_rect.h"

namespace vkvol::plan {
namespace {

// Eye rays per image axis, spread over the saturation pass's rectangle: 576 rays of ≲ 100 steps.
constexpr int kRaysPerAxis = 24;

// Cost model, in units of one shaded eye fragment of the technique, fitted to lavapipe frames at
// 512², 256 slices, 16f on the MNI152 head and the demo cloud (docs/MODEL.md has the numbers):
//   - a stencil-rejected fragment still costs kRejectedCost of a shaded one (rasterization and the
//     early test; the fit gives 0–0.07);
//   - a saturation pass costs kSaturationPixel* per pixel of its rectangle: with view-aligned's
//     draw split in two around it, about one view-aligned fragment; a quarter of a half-angle eye
//     fragment (those fetch the light buffer too).
// Termination is chosen when the saving exceeds the cost by kMargin, so a scene near break-even
// keeps the simpler frame.
constexpr double kRejectedCost = 0.05;
constexpr double kSaturationPixelViewAligned = 0.9;
constexpr double kSaturationPixelLit = 0.25;
constexpr double kMargin = 1.25;

struct Ray {
  glm::dvec3 origin, dir;
};

// Through pixel position (x, y) of the image, pointing away from the camera.
Ray unproject(const EyeSlicing& s, double x, double y) {
  const glm::dvec2 ndc(2.0 * x / s.width - 1.0, 2.0 * y / s.height - 1.0);
  // Two depths inside the clip volume under either depth convention ([0, 1] or [−1, 1]).
  const glm::dvec4 a = s.matrices.inv_view_proj * glm::dvec4(ndc, 0.0, 1.0);
  const glm::dvec4 b = s.matrices.inv_view_proj * glm::dvec4(ndc, 0.5, 1.0);
  const glm::dvec3 pa = glm::dvec3(a) / a.w, pb = glm::dvec3(b) / b.w;
  glm::dvec3 dir = glm::normalize(pb - pa);
  if (glm::dot(dir, s.view_dir) < 0.0) dir = -dir;
  return {pa, dir};
}

// The ray's parameter range inside `box` (t0 ≥ t1: it misses).
std::pair<double, double> clip_to_box(const Ray& r, const Box& box) {
  double t0 = -1e300, t1 = 1e300;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(r.dir[a]) < 1e-300) {
      if (r.origin[a] < box.min[a] || r.origin[a] > box.max[a]) return {1.0, 0.0};
      continue;
    }
    double ta = (box.min[a] - r.origin[a]) / r.dir[a], tb = (box.max[a] - r.origin[a]) / r.dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return {t0, t1};
}

}  // namespace

CoarseVolume CoarseVolume::average(const VoxelRows& volume, int max_cells) {
  CoarseVolume c;
  const glm::ivec3 n = volume.dims();
  if (n.x <= 0 || n.y <= 0 || n.z <= 0) return c;
  glm::ivec3 block;
  for (int a = 0; a < 3; ++a) block[a] = (n[a] + max_cells - 1) / max_cells;
  c.dims_ = (n + block - 1) / block;
  const VolumeView& view = volume.view();
  c.cell_ = glm::dvec3(block) * glm::abs(view.spacing);
  // Block b covers voxels [b·block, (b + 1)·block): its centre sits (block − 1)/2 voxels in.
  c.first_centre_ = view.origin + view.spacing * (glm::dvec3(block) - 1.0) * 0.5;
  std::vector<double> values(std::size_t(n.x));
  std::vector<double> sums(std::size_t(c.dims_.x) * c.dims_.y * c.dims_.z, 0.0);
  std::vector<int> counts(sums.size(), 0);
  for (int k = 0; k < n.z; ++k)
    for (int j = 0; j < n.y; ++j) {
      volume.read(j, k, values.data());
      const std::size_t row = (std::size_t(k / block.z) * c.dims_.y + j / block.y) * c.dims_.x;
      for (int i = 0; i < n.x; ++i) {
        sums[row + i / block.x] += values[std::size_t(i)];
        ++counts[row + i / block.x];
      }
    }
  c.means_.resize(sums.size());
  for (std::size_t i = 0; i < sums.size(); ++i) c.means_[i] = float(sums[i] / std::max(counts[i], 1));
  return c;
}

double CoarseVolume::value(glm::dvec3 world) const {
  // A non-finite position would become an out-of-range index below.
  if (!std::isfinite(world.x) || !std::isfinite(world.y) || !std::isfinite(world.z)) return 0.0;
  const glm::dvec3 u = glm::clamp((world - first_centre_) / cell_, glm::dvec3(0.0), glm::dvec3(dims_ - 1));
  const glm::ivec3 i0 = glm::min(glm::ivec3(u), dims_ - 1);
  const glm::ivec3 i1 = glm::min(i0 + 1, dims_ - 1);
  const glm::dvec3 f = u - glm::dvec3(i0);
  auto at = [&](int x, int y, int z) { return double(means_[(std::size_t(z) * dims_.y + y) * dims_.x + x]); };
  const double x00 = glm::mix(at(i0.x, i0.y, i0.z), at(i1.x, i0.y, i0.z), f.x);
  const double x10 = glm::mix(at(i0.x, i1.y, i0.z), at(i1.x, i1.y, i0.z), f.x);
  const double x01 = glm::mix(at(i0.x, i0.y, i1.z), at(i1.x, i0.y, i1.z), f.x);
  const double x11 = glm::mix(at(i0.x, i1.y, i1.z), at(i1.x, i1.y, i1.z), f.x);
  return glm::mix(glm::mix(x00, x10, f.y), glm::mix(x01, x11, f.y), f.z);
}

bool TerminationEstimate::pays() const { return saving > kMargin * cost; }

TerminationEstimate estimate_termination(const CoarseVolume& coarse, const TransferTable& table,
                                         const EyeSlicing& s, double needed_depth, bool lit) {
  TerminationEstimate e;
  const int interval = std::max(s.interval, 1);
  e.saturation_passes = s.slices_drawn > 0 ? (s.slices_drawn - 1) / interval : 0;
  const slicing::PixelRect rect = slicing::project_box_rect(s.matrices.view_proj, s.draw_box, s.width, s.height, 1.0);
  e.footprint_pixels = rect.area();
  if (coarse.empty() || e.footprint_pixels <= 0.0 || !(s.spacing_world > 0.0)) return e;

  // Slice index of a point: 0 at the draw box's first plane in eye order.
  double front = 1e300;
  for (int c = 0; c < 8; ++c) {
    front = std::min(front, glm::dot(s.axis, s.draw_box.corner(c)));
  }
  auto slice_at = [&](glm::dvec3 p) { return (glm::dot(s.axis, p) - front) / s.spacing_world; };

  const double step = coarse.cell_world();
  const double ray_weight = e.footprint_pixels / double(kRaysPerAxis * kRaysPerAxis);
  int rays_covered = 0, rays_saturated = 0;  // covered: meeting visible material
  double first = 1e300;
  for (int yi = 0; yi < kRaysPerAxis; ++yi)
    for (int xi = 0; xi < kRaysPerAxis; ++xi) {
      const double x = rect.x + (xi + 0.5) * rect.width / kRaysPerAxis;
      const double y = rect.y + (yi + 0.5) * rect.height / kRaysPerAxis;
      const Ray ray = unproject(s, x, y);
      auto [t0, t1] = clip_to_box(ray, s.draw_box);
      t0 = std::max(t0, 0.0);
      if (!(t1 > t0) || !std::isfinite(t1 - t0)) continue;
      // Brick skipping draws about the span between the first and last visible sample (one step
      // of margin either side), so that span's slices are the ray's eye fragments.
      double depth = 0.0, visible_from = -1.0, visible_to = -1.0, saturated = -1.0;
      // Counted steps: `ta += step` would stall where step falls below ta's last digit.
      const double steps = std::min(std::ceil((t1 - t0) / step), 1e5);
      for (double i = 0; i < steps; ++i) {
        const double ta = t0 + i * step, tb = std::min(ta + step, t1);
        const double sigma = std::max(table.lookup(coarse.value(ray.origin + 0.5 * (ta + tb) * ray.dir)).a, 0.0);
        if (!(sigma > 0.0)) continue;
        if (visible_from < 0.0) visible_from = std::max(ta - step, t0);
        visible_to = std::min(tb + step, t1);
        // Midpoint rule for the optical depth; the crossing interpolated within its step.
        if (saturated < 0.0 && depth + sigma * (tb - ta) >= needed_depth)
          saturated = std::ceil(slice_at(ray.origin + (ta + (needed_depth - depth) / sigma) * ray.dir));
        depth += sigma * (tb - ta);
      }
      if (visible_from < 0.0) continue;
      ++rays_covered;
      const double s0 = slice_at(ray.origin + visible_from * ray.dir), s1 = slice_at(ray.origin + visible_to * ray.dir);
      e.eye_fragments += ray_weight * (s1 - s0);
      if (saturated < 0.0) continue;
      // The pixel is stopped by the pass after the interval its slice falls in.
      const double stopped = (std::floor(saturated / interval) + 1.0) * interval;
      e.saved_fragments += ray_weight * std::max(0.0, s1 - stopped);
      first = std::min(first, saturated);
      ++rays_saturated;
    }
  e.saturated_rays = rays_covered > 0 ? double(rays_saturated) / rays_covered : 0.0;
  if (rays_saturated > 0) e.first_saturated_slice = int(first);
  e.saving = e.saved_fragments * (1.0 - kRejectedCost);
  e.cost = e.saturation_passes * e.footprint_pixels * (lit ? kSaturationPixelLit : kSaturationPixelViewAligned);
  return e;
}

}  // namespace vkvol::plan
