#include "reference/light_transmittance.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

namespace vkvol::reference {
namespace {

// Distance along `dir` from `p` (inside the box) to where the ray leaves the box.
double exit_distance(const Box& box, glm::dvec3 p, glm::dvec3 dir) {
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0.0) t = std::min(t, (box.max[a] - p[a]) / dir[a]);
    if (dir[a] < 0.0) t = std::min(t, (box.min[a] - p[a]) / dir[a]);
  }
  return std::isfinite(t) ? std::max(t, 0.0) : 0.0;
}

}  // namespace

double optical_depth_to_light(const Volume& volume, const TransferTable& table, const Light& light, glm::dvec3 p,
                              double h) {
  glm::dvec3 towards;
  double length;
  const Box box = volume.bounds();
  if (light.type == LightType::Directional) {
    towards = -glm::normalize(light.direction);
    length = exit_distance(box, p, towards);
  } else {
    const glm::dvec3 d = light.position - p;
    const double dist = glm::length(d);
    if (!(dist > 0.0)) return 0.0;
    towards = d / dist;
    length = std::min(dist, exit_distance(box, p, towards));
  }
  double tau = 0.0;
  for (double s = 0.0; s < length; s += h) {
    const double e = std::min(s + h, length);
    const glm::dvec3 q = p + towards * (0.5 * (s + e));
    tau += table.lookup(volume.sample_voxel(volume.world_to_voxel(q))).a * (e - s);
  }
  return tau;
}

TransmittanceGrid TransmittanceGrid::build(const Volume& volume, const TransferTable& table, const Light& light,
                                           double nodes_per_voxel, double step_world, int threads) {
  TransmittanceGrid g;
  const glm::ivec3 dims = volume.dims();
  for (int a = 0; a < 3; ++a)
    g.nodes_[a] = dims[a] == 1 ? 1 : int(std::ceil((dims[a] - 1) * std::max(nodes_per_voxel, 1.0))) + 1;
  const Box box = volume.bounds();
  g.origin_ = box.min;
  for (int a = 0; a < 3; ++a) g.spacing_[a] = g.nodes_[a] > 1 ? box.size()[a] / (g.nodes_[a] - 1) : 1.0;
  g.values_.assign(std::size_t(g.nodes_.x) * g.nodes_.y * g.nodes_.z, 1.0);

  std::atomic<int> next{0};
  auto work = [&] {
    for (int k = next++; k < g.nodes_.z; k = next++)
      for (int j = 0; j < g.nodes_.y; ++j)
        for (int i = 0; i < g.nodes_.x; ++i) {
          const glm::dvec3 p = g.origin_ + glm::dvec3(i, j, k) * g.spacing_;
          g.values_[(std::size_t(k) * g.nodes_.y + j) * g.nodes_.x + i] =
              std::exp(-optical_depth_to_light(volume, table, light, p, step_world));
        }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return g;
}

double TransmittanceGrid::at(glm::dvec3 world) const {
  double c[3];
  int i0[3], i1[3];
  for (int a = 0; a < 3; ++a) {
    const double x = std::clamp((world[a] - origin_[a]) / spacing_[a], 0.0, double(nodes_[a] - 1));
    const double f = std::floor(x);
    i0[a] = int(f);
    i1[a] = std::min(i0[a] + 1, nodes_[a] - 1);
    c[a] = x - f;
  }
  auto v = [&](int i, int j, int k) { return values_[(std::size_t(k) * nodes_.y + j) * nodes_.x + i]; };
  const double x00 = v(i0[0], i0[1], i0[2]) + c[0] * (v(i1[0], i0[1], i0[2]) - v(i0[0], i0[1], i0[2]));
  const double x10 = v(i0[0], i1[1], i0[2]) + c[0] * (v(i1[0], i1[1], i0[2]) - v(i0[0], i1[1], i0[2]));
  const double x01 = v(i0[0], i0[1], i1[2]) + c[0] * (v(i1[0], i0[1], i1[2]) - v(i0[0], i0[1], i1[2]));
  const double x11 = v(i0[0], i1[1], i1[2]) + c[0] * (v(i1[0], i1[1], i1[2]) - v(i0[0], i1[1], i1[2]));
  const double y0 = x00 + c[1] * (x10 - x00), y1 = x01 + c[1] * (x11 - x01);
  return y0 + c[2] * (y1 - y0);
}

}  // namespace vkvol::reference
