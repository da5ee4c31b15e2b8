#include "reference/translucent_light_field.h"

#include <algorithm>
#include <cmath>

#include "scene/diffusion.h"

namespace vkvol::reference {
namespace {


// Normalised 1D kernel with the given variance (in cells²): three taps while that is exact
// (variance ≤ 1/2), a sampled Gaussian beyond.
std::vector<double> blur_kernel(double variance) {
  if (variance <= 0.5) return {0.5 * variance, 1.0 - variance, 0.5 * variance};
  const double sigma = std::sqrt(variance);
  const int half = int(std::ceil(4.0 * sigma));
  std::vector<double> k(std::size_t(2 * half + 1));
  double sum = 0.0;
  for (int i = -half; i <= half; ++i) sum += k[std::size_t(i + half)] = std::exp(-0.5 * i * i / variance);
  for (double& w : k) w /= sum;
  return k;
}

// Convolves the rgb planes of `field` (n×n, clamped at the borders) along x and then y.
void blur(std::vector<glm::dvec3>& field, int n, const std::vector<double>& kernel, std::vector<glm::dvec3>& scratch) {
  const int half = int(kernel.size() / 2);
  scratch.resize(field.size());
  for (int pass = 0; pass < 2; ++pass) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        glm::dvec3 sum(0.0);
        for (int t = -half; t <= half; ++t) {
          const int a = std::clamp((pass == 0 ? i : j) + t, 0, n - 1);
          sum += kernel[std::size_t(t + half)] * (pass == 0 ? field[std::size_t(j) * n + a] : field[std::size_t(a) * n + i]);
        }
        scratch[std::size_t(j) * n + i] = sum;
      }
    field.swap(scratch);
  }
}

}  // namespace

TranslucentLightField TranslucentLightField::build(const Volume& volume, const TransferTable& table,
                                                   const MediumRegion& region, const IndirectLight& indirect,
                                                   double phase_g, const Light& light, int rays_per_side,
                                                   double step_world) {
  const bool physical = indirect.model == IndirectModel::Physical;
  const IndirectLight spread = effective_indirect(indirect, table, phase_g);
  const double escape = diffusion::escape_rate(table);
  TranslucentLightField f;
  const Box& box = region.box;
  const double r = std::max(0.5 * box.diagonal(), 1e-12);
  f.axis_ = glm::normalize(light.direction);
  const glm::dvec3 helper = std::abs(f.axis_.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  f.e1_ = glm::normalize(glm::cross(f.axis_, helper));
  f.e2_ = glm::cross(f.axis_, f.e1_);
  f.half_width_ = r;
  f.origin_ = box.center() - f.axis_ * r;
  f.step_ = step_world;
  f.rays_ = std::max(rays_per_side, 2);
  f.steps_ = int(std::ceil(2.0 * r / step_world)) + 1;
  const int n = f.rays_;
  const double cell = 2.0 * r / (n - 1);
  f.unlit_ = physical ? glm::dvec4(0.0, 0.0, 0.0, 1.0) : glm::dvec4(1.0);
  f.values_.assign(std::size_t(f.steps_) * n * n, glm::vec4(f.unlit_));

  // Distance law: variance D·tan²(θ/2) per unit distance.
  const double t = std::tan(glm::radians(0.5 * spread.blur_angle_deg));
  const double variance_cells = spread.blur_reference_distance * t * t * step_world / (cell * cell);
  const std::vector<double> kernel = blur_kernel(variance_cells);

  std::vector<double> direct(std::size_t(n) * n, 1.0);
  std::vector<glm::dvec3> indirect_light(std::size_t(n) * n, glm::dvec3(f.unlit_)), scratch;
  for (int k = 1; k < f.steps_; ++k) {
    if (variance_cells > 0.0) blur(indirect_light, n, kernel, scratch);
    const double depth = (k - 0.5) * step_world;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 p = f.origin_ + f.axis_ * depth + f.e1_ * (-r + cell * i) + f.e2_ * (-r + cell * j);
        const std::size_t idx = std::size_t(j) * n + i;
        if (region.contains(p)) {
          const double value = volume.sample_voxel(volume.world_to_voxel(p));
          const glm::dvec4 entry = table.lookup(value);
          if (physical && !(entry.a > 0.0)) {
            indirect_light[idx] *= std::exp(-escape * step_world);  // diffuse light leaving the medium
          } else if (physical) {
            // φ_m' = φ_m·e^{−σ_tr Δ} + σ·S·T_d·∫ (scene/diffusion.h), then T_d' = T_d·e^{−σΔ}.
            const glm::dvec3 albedo(entry), x = diffusion::transport_ratio(albedo, phase_g);
            const glm::dvec3 gain = diffusion::source_gain(albedo, phase_g);
            for (int c = 0; c < 3; ++c) {
              const double sigma_tr = entry.a * x[c];
              indirect_light[idx][c] = indirect_light[idx][c] * std::exp(-sigma_tr * step_world) +
                                       entry.a * gain[c] * direct[idx] * diffusion::step_source(entry.a, sigma_tr, step_world);
            }
          } else {
            indirect_light[idx] *= glm::exp(-table.lookup_indirect(value) * step_world);
          }
          direct[idx] *= std::exp(-entry.a * step_world);
        } else if (physical) {
          indirect_light[idx] *= std::exp(-escape * step_world);  // outside the medium altogether
        }
        f.values_[(std::size_t(k) * n + j) * n + i] = glm::vec4(glm::vec3(indirect_light[idx]), float(direct[idx]));
      }
  }
  return f;
}

glm::dvec4 TranslucentLightField::at(glm::dvec3 p) const {
  const glm::dvec3 q = p - origin_;
  const double scale = (rays_ - 1) / (2.0 * half_width_);
  const glm::dvec3 uvt((glm::dot(q, e1_) + half_width_) * scale, (glm::dot(q, e2_) + half_width_) * scale,
                       glm::dot(q, axis_) / step_);
  const int hi[3] = {rays_ - 1, rays_ - 1, steps_ - 1};
  int i0[3], i1[3];
  double c[3];
  for (int a = 0; a < 3; ++a) {
    if (!(uvt[a] >= 0.0 && uvt[a] <= hi[a])) return unlit_;
    const double fl = std::floor(uvt[a]);
    i0[a] = std::min(int(fl), hi[a]);
    i1[a] = std::min(i0[a] + 1, hi[a]);
    c[a] = uvt[a] - fl;
  }
  auto v = [&](int i, int j, int k) { return glm::dvec4(values_[(std::size_t(k) * rays_ + j) * rays_ + i]); };
  const glm::dvec4 x00 = glm::mix(v(i0[0], i0[1], i0[2]), v(i1[0], i0[1], i0[2]), c[0]);
  const glm::dvec4 x10 = glm::mix(v(i0[0], i1[1], i0[2]), v(i1[0], i1[1], i0[2]), c[0]);
  const glm::dvec4 x01 = glm::mix(v(i0[0], i0[1], i1[2]), v(i1[0], i0[1], i1[2]), c[0]);
  const glm::dvec4 x11 = glm::mix(v(i0[0], i1[1], i1[2]), v(i1[0], i1[1], i1[2]), c[0]);
  return glm::mix(glm::mix(x00, x10, c[1]), glm::mix(x01, x11, c[1]), c[2]);
}

}  // namespace vkvol::reference
