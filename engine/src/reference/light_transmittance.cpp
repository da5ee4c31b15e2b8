#include "reference/light_transmittance.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

namespace vkvol::reference {
namespace {

// Distance along `dir` from `p` to where the ray leaves the box (0 if it starts outside going out).
double exit_distance(const Box& box, glm::dvec3 p, glm::dvec3 dir) {
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0.0) t = std::min(t, (box.max[a] - p[a]) / dir[a]);
    if (dir[a] < 0.0) t = std::min(t, (box.min[a] - p[a]) / dir[a]);
  }
  return std::isfinite(t) ? std::max(t, 0.0) : 0.0;
}

// σ at a world point; nothing outside the medium's region.
double extinction(const Volume& volume, const TransferTable& table, const MediumRegion& region, glm::dvec3 p) {
  return region.contains(p) ? table.lookup(volume.sample_voxel(volume.world_to_voxel(p))).a : 0.0;
}

void perpendicular_basis(glm::dvec3 n, glm::dvec3& e1, glm::dvec3& e2) {
  const glm::dvec3 helper = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  e1 = glm::normalize(glm::cross(n, helper));
  e2 = glm::cross(n, e1);
}

}  // namespace

double optical_depth_to_light(const Volume& volume, const TransferTable& table, const MediumRegion& region,
                              const Light& light, glm::dvec3 p, double h) {
  glm::dvec3 towards;
  double length;
  const Box& box = region.box;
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
    tau += extinction(volume, table, region, p + towards * (0.5 * (s + e))) * (e - s);
  }
  return tau;
}

TransmittanceGrid TransmittanceGrid::build(const Volume& volume, const TransferTable& table, const MediumRegion& region,
                                           const Light& light, int rays_per_side, double step_world, int threads) {
  TransmittanceGrid g;
  g.volume_ = &volume;
  g.table_ = table;
  g.region_ = region;
  g.light_ = light;
  g.step_ = step_world;
  const Box box = volume.bounds();
  const glm::dvec3 c = box.center();
  const double r = std::max(0.5 * box.diagonal(), 1e-12);
  g.rays_ = std::max(rays_per_side, 2);

  double length;
  if (light.type == LightType::Directional) {
    g.axis_ = glm::normalize(light.direction);
    perpendicular_basis(g.axis_, g.e1_, g.e2_);
    g.half_width_ = r;
    g.origin_ = c - g.axis_ * r;
    length = 2.0 * r;
  } else {
    const glm::dvec3 to_c = c - light.position;
    const double dist = glm::length(to_c);
    g.axis_ = dist > 0.0 ? to_c / dist : glm::dvec3(0, -1, 0);
    perpendicular_basis(g.axis_, g.e1_, g.e2_);
    // Rays through the sphere's silhouette; from inside the sphere, a 160° bundle (the rest
    // falls back to direct marching).
    g.half_width_ = dist > r * 1.0001 ? 1.02 * r / std::sqrt(dist * dist - r * r) : std::tan(glm::radians(80.0));
    g.origin_ = light.position;
    length = dist + r;
  }
  g.steps_ = int(std::ceil(length / step_world)) + 1;
  g.values_.assign(std::size_t(g.rays_) * g.rays_ * g.steps_, 1.0f);

  std::atomic<int> next{0};
  auto work = [&] {
    for (int j = next++; j < g.rays_; j = next++)
      for (int i = 0; i < g.rays_; ++i) {
        const double a = -g.half_width_ + 2.0 * g.half_width_ * i / (g.rays_ - 1);
        const double b = -g.half_width_ + 2.0 * g.half_width_ * j / (g.rays_ - 1);
        glm::dvec3 o, d;
        if (light.type == LightType::Directional) {
          o = g.origin_ + g.e1_ * a + g.e2_ * b;
          d = g.axis_;
        } else {
          o = g.origin_;
          d = glm::normalize(g.axis_ + g.e1_ * a + g.e2_ * b);
        }
        float* out = &g.values_[(std::size_t(j) * g.rays_ + i) * g.steps_];
        double tau = 0.0;
        out[0] = 1.0f;
        for (int k = 1; k < g.steps_; ++k) {
          tau += extinction(volume, table, region, o + d * ((k - 0.5) * step_world)) * step_world;
          out[k] = float(std::exp(-tau));
        }
      }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return g;
}

bool TransmittanceGrid::grid_coordinates(glm::dvec3 p, glm::dvec3& uvt) const {
  double a, b, t;
  if (light_.type == LightType::Directional) {
    const glm::dvec3 q = p - origin_;
    a = glm::dot(q, e1_);
    b = glm::dot(q, e2_);
    t = glm::dot(q, axis_);
  } else {
    const glm::dvec3 q = p - origin_;
    const double z = glm::dot(q, axis_);
    if (!(z > 0.0)) return false;
    a = glm::dot(q, e1_) / z;
    b = glm::dot(q, e2_) / z;
    t = glm::length(q);
  }
  const double scale = (rays_ - 1) / (2.0 * half_width_);
  uvt = {(a + half_width_) * scale, (b + half_width_) * scale, t / step_};
  return uvt.x >= 0.0 && uvt.y >= 0.0 && uvt.x <= rays_ - 1 && uvt.y <= rays_ - 1 && uvt.z >= 0.0 &&
         uvt.z <= steps_ - 1;
}

double TransmittanceGrid::march(glm::dvec3 p) const {
  return std::exp(-optical_depth_to_light(*volume_, table_, region_, light_, p, step_));
}

double TransmittanceGrid::at(glm::dvec3 p) const {
  glm::dvec3 uvt;
  if (!grid_coordinates(p, uvt)) return march(p);
  int i0[3], i1[3];
  double c[3];
  const int hi[3] = {rays_ - 1, rays_ - 1, steps_ - 1};
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(uvt[a]);
    i0[a] = std::min(int(f), hi[a]);
    i1[a] = std::min(i0[a] + 1, hi[a]);
    c[a] = uvt[a] - f;
  }
  auto v = [&](int i, int j, int k) { return double(values_[(std::size_t(j) * rays_ + i) * steps_ + k]); };
  const double x00 = v(i0[0], i0[1], i0[2]) + c[0] * (v(i1[0], i0[1], i0[2]) - v(i0[0], i0[1], i0[2]));
  const double x10 = v(i0[0], i1[1], i0[2]) + c[0] * (v(i1[0], i1[1], i0[2]) - v(i0[0], i1[1], i0[2]));
  const double x01 = v(i0[0], i0[1], i1[2]) + c[0] * (v(i1[0], i0[1], i1[2]) - v(i0[0], i0[1], i1[2]));
  const double x11 = v(i0[0], i1[1], i1[2]) + c[0] * (v(i1[0], i1[1], i1[2]) - v(i0[0], i1[1], i1[2]));
  const double y0 = x00 + c[1] * (x10 - x00), y1 = x01 + c[1] * (x11 - x01);
  return y0 + c[2] * (y1 - y0);
}

}  // namespace vkvol::reference
