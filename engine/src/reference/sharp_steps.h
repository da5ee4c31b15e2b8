// Steps through sharp transfer functions. The references integrate σ along a ray by the midpoint
// rule, which is exact where σ varies linearly across a step and first order where the transfer
// function turns sharply inside it (a bone threshold crossed within a quarter voxel): there a
// fixed step left the bone shell 4 % off its own refinement. The midpoints of a step and its two
// neighbours, which the march samples anyway, show such steps, and only those are split, into
// substeps across which σ changes optical depth by at most about kSubstepDepthChange.
#pragma once

#include <algorithm>
#include <cmath>

namespace vkvol::reference {

inline constexpr double kSubstepDepthChange = 0.02;
inline constexpr int kMaxSubsteps = 64;

// Substeps for a step of length h from σ at its midpoint and at its neighbours' midpoints.
inline int substeps(double h, double sigma_before, double sigma, double sigma_after) {
  const double change =
      0.5 * h * (std::max({sigma_before, sigma, sigma_after}) - std::min({sigma_before, sigma, sigma_after}));
  if (!(change > kSubstepDepthChange)) return 1;
  return std::min(kMaxSubsteps, int(std::ceil(change / kSubstepDepthChange)));
}

// Optical depth of [a, b] by the midpoint rule over n substeps; sigma(t) gives σ at t, and
// sigma_middle is σ at the step's midpoint (the whole step's sample when n = 1).
template <class Sigma>
double step_depth(Sigma&& sigma, double a, double b, double sigma_middle, int n) {
  if (n == 1) return sigma_middle * (b - a);
  const double h = (b - a) / n;
  double tau = 0.0;
  for (int i = 0; i < n; ++i) tau += sigma(a + (i + 0.5) * h) * h;
  return tau;
}

}  // namespace vkvol::reference
