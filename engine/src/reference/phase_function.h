// The Henyey–Greenstein phase function both references use, and its inverse-CDF sample.
// cos θ is between the light's direction of travel before and after scattering.
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace vkvol::reference {

inline constexpr double kInvFourPi = 0.07957747154594767;

inline double phase_hg(double cos_theta, double g) {
  const double denom = 1.0 + g * g - 2.0 * g * cos_theta;
  return kInvFourPi * (1.0 - g * g) / (denom * std::sqrt(denom));
}

// cos θ distributed as phase_hg(·, g) for a uniform u in [0, 1).
inline double sample_hg_cos(double g, double u) {
  if (std::abs(g) < 1e-4) return 1.0 - 2.0 * u;
  const double s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
  return std::clamp((1.0 + g * g - s * s) / (2.0 * g), -1.0, 1.0);
}

// A unit direction at angle acos(cos_theta) from unit `axis`, at azimuth 2π·u.
inline glm::dvec3 direction_about(glm::dvec3 axis, double cos_theta, double u) {
  // Frisvad-style orthonormal basis, branch-free apart from the sign (Duff et al. 2017).
  const double sign = std::copysign(1.0, axis.z);
  const double a = -1.0 / (sign + axis.z), b = axis.x * axis.y * a;
  const glm::dvec3 t1(1.0 + sign * axis.x * axis.x * a, sign * b, -sign * axis.x);
  const glm::dvec3 t2(b, sign + axis.y * axis.y * a, -axis.y);
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
  const double phi = 6.283185307179586 * u;
  return glm::normalize(sin_theta * (std::cos(phi) * t1 + std::sin(phi) * t2) + cos_theta * axis);
}

}  // namespace vkvol::reference
