#include "test_volumes.h"

#include <algorithm>
#include <cmath>

namespace vkvol::test {

Volume smooth_blobs(int n, VoxelType type) {
  const double h = 2.0 / (n - 1);
  Volume v = Volume::create({n, n, n}, type, glm::dvec3(h), glm::dvec3(-1.0)).value();
  const glm::dvec3 centres[3] = {{-0.3, -0.2, 0.1}, {0.35, 0.25, -0.2}, {0.0, 0.3, 0.4}};
  const double radii[3] = {0.35, 0.3, 0.25};
  const double full = type == VoxelType::UInt8 ? 255.0 : type == VoxelType::Float32 ? 1.0 : 65535.0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 p = glm::dvec3(-1.0) + h * glm::dvec3(i, j, k);
        double s = 0.0;
        for (int b = 0; b < 3; ++b) {
          const double r = glm::length(p - centres[b]) / radii[b];
          s += std::exp(-r * r);
        }
        v.set_value(i, j, k, std::min(s, 1.0) * full);
      }
  v.update_range();
  return v;
}

Volume constant_volume(glm::ivec3 dims, double value, glm::dvec3 spacing) {
  Volume v = Volume::create(dims, VoxelType::Float32, spacing).value();
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) v.set_value(i, j, k, value);
  v.update_range();
  return v;
}

TransferFunction ramp_tf(double max_alpha, double reference_length) {
  TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = reference_length;
  tf.points = {{0.0, {0.0, 0.0, 0.0}, 0.0},
               {0.2, {0.2, 0.3, 0.9}, 0.2 * max_alpha},
               {0.6, {0.9, 0.5, 0.2}, 0.6 * max_alpha},
               {1.0, {1.0, 1.0, 0.9}, max_alpha}};
  return tf;
}

Volume dense_ball(int n, double radius) {
  const double h = 2.0 / (n - 1);
  Volume v = Volume::create({n, n, n}, VoxelType::Float32, glm::dvec3(h), glm::dvec3(-1.0)).value();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double r = glm::length(glm::dvec3(-1.0) + h * glm::dvec3(i, j, k));
        v.set_value(i, j, k, std::clamp((radius - r) / 0.15, 0.0, 1.0));
      }
  v.update_range();
  return v;
}

TransferFunction normalized_ramp_tf(double reference_length) {
  TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = reference_length;
  tf.points = {{0.00, {0.00, 0.00, 0.00}, 0.00},
               {0.10, {0.50, 0.08, 0.02}, 0.00},
               {0.35, {0.90, 0.30, 0.05}, 0.01},
               {0.65, {1.00, 0.70, 0.25}, 0.08},
               {1.00, {1.00, 0.97, 0.90}, 0.50}};
  return tf;
}

TransferFunction dense_tf() {
  TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = 0.05;
  tf.points = {{0.0, {0.0, 0.0, 0.0}, 0.0}, {0.3, {0.9, 0.4, 0.1}, 0.3}, {1.0, {0.2, 0.6, 1.0}, 0.5}};
  return tf;
}

TransferFunction wax_tf(std::optional<glm::dvec3> transport, double blur_deg) {
  TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = 0.05;
  const std::optional<glm::dvec3> clear = transport ? std::optional(glm::dvec3(1.0)) : std::nullopt;
  tf.points = {{0.0, {1, 1, 1}, 0.0, clear},
               {0.5, {1, 1, 1}, 0.0, clear},
               {0.6, {1, 0.9, 0.8}, 0.3, transport},
               {1.0, {1, 0.9, 0.8}, 0.3, transport}};
  tf.indirect.blur_angle_deg = blur_deg;
  tf.indirect.blur_reference_distance = 0.1;
  return tf;
}

}  // namespace vkvol::test
