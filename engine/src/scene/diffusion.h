// The physical indirect light (IndirectModel::Physical, docs/MODEL.md): the diffusion
// approximation's diffuse fluence below a lit surface, written as a quantity marched along the
// light like Kniss's indirect buffer. The GLSL twin is shaders/include/diffusion.glsl; the two
// must agree term by term.
//
// For a medium of extinction σ, single-scattering albedo a and phase asymmetry g, diffusion theory
// gives the transport coefficient σ_tr = σ·x with x = √(3(1 − a)(1 − a·g)), and for a collimated
// beam of irradiance E0 entering a half-space (P1 with the beam's forward flux as a source, Marshak
// boundary, no index mismatch) the diffuse fluence
//   φ(z) = K·(B·e^{−σ_tr z} − e^{−σ z})·E0,   K = 3a(1 + g − a·g)/(1 − x²),
//   K·B = (K·(r + 2) − 6a·g)/(r + 2x),   r = 3(1 − a·g).
// That is φ = φ_m + K·(B − 1)·T_d with T_d = e^{−σz} and φ_m the solution of
//   dφ_m/dz = −σ_tr·φ_m + σ·S·T_d,   φ_m(0) = 0,   S = (1 − x)·K·B,
// which can be marched slice by slice through a heterogeneous medium. Both S and K·(B − 1) are
// finite for every a in [0, 1] and g in (−1, 1) (the 1 − x² cancels).
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

#include "vkvol/transfer_function.h"

namespace vkvol::diffusion {

// Two calibrations against the path tracer (docs/MODEL.md, "Physical indirect light"). A march
// along the light sees only the face the light entered by; the light a finite body loses through
// its other faces it cannot see, and in a conservative medium (x → 0) its fluence would never
// decay. So x is kept at least kMinTransportRatio (as if the albedo were at most ~0.98), and both
// gains are scaled by kFluenceGain, which made the wax block and the demo cloud right on average.
inline constexpr double kMinTransportRatio = 0.25;
inline constexpr double kFluenceGain = 0.85;

// x = σ_tr/σ per channel, at least kMinTransportRatio.
inline glm::dvec3 transport_ratio(glm::dvec3 albedo, double g) {
  const glm::dvec3 a = glm::clamp(albedo, 0.0, 1.0);
  return glm::max(glm::sqrt(3.0 * (1.0 - a) * (1.0 - a * g)), glm::dvec3(kMinTransportRatio));
}

// S: the diffuse fluence created per unit optical depth of direct light (the march's source).
// Kept ≥ 0: it goes negative only for low albedo with backward scattering, where x > 1 and
// diffusion does not hold.
inline glm::dvec3 source_gain(glm::dvec3 albedo, double g) {
  const glm::dvec3 a = glm::clamp(albedo, 0.0, 1.0), x = transport_ratio(a, g), r = 3.0 * (1.0 - a * g);
  const glm::dvec3 s = (3.0 * a * (1.0 + g - a * g) * (r + 2.0) / (1.0 + x) - 6.0 * a * g * (1.0 - x)) / (r + 2.0 * x);
  return glm::max(kFluenceGain * s, glm::dvec3(0.0));
}

// K·(B − 1): the fluence the boundary adds in proportion to the direct light, φ − φ_m. Negative for
// strongly forward scattering, where diffusion fails near the boundary (the sum is kept ≥ 0).
inline glm::dvec3 boundary_gain(glm::dvec3 albedo, double g) {
  const glm::dvec3 a = glm::clamp(albedo, 0.0, 1.0), x = transport_ratio(a, g), r = 3.0 * (1.0 - a * g);
  return kFluenceGain * (6.0 * a * (1.0 + g - a * g) / (1.0 + x) - 6.0 * a * g) / (r + 2.0 * x);
}

// ∫_0^Δ e^{−σ s}·e^{−σ_tr (Δ − s)} ds: a step's source weight with T_d = 1 at its start.
inline double step_source(double sigma, double sigma_tr, double step) {
  const double d = sigma - sigma_tr;
  const double inner = std::abs(d * step) < 1e-6 ? step * (1.0 - 0.5 * d * step) : -std::expm1(-d * step) / d;
  return std::exp(-sigma_tr * step) * inner;
}

// Diffusion's lateral spread as the march's blur: a lateral mode of wavenumber k decays along the
// light as √(σ_tr² + k²) ≈ σ_tr + k²/(2σ_tr), and as σ_tr + v·k²/2 under a Gaussian blur whose
// per-axis variance grows by v per unit distance, so v = 1/σ_tr. The blur is one per frame: σ_tr
// is the densest material's, its mean over the channels.
inline double blur_rate(const TransferTable& table, double g) {
  const glm::vec4* densest = nullptr;
  for (const glm::vec4& e : table.entries)
    if (e.a > 0.0f && (!densest || e.a > densest->a)) densest = &e;
  if (!densest) return 0.0;
  const glm::dvec3 x = transport_ratio(glm::dvec3(*densest), g);
  return 3.0 / (double(densest->a) * (x.r + x.g + x.b));
}

// Outside the medium the diffuse light is leaving it: there the fluence decays at three times
// the densest material's σ, lost within a third of its mean free path. (Zeroing it outright is a
// projection whose loss per step grows like √(step): the image would depend on the slice count.)
inline constexpr double kEscapeRate = 3.0;
inline double escape_rate(const TransferTable& table) {
  double densest = 0.0;
  for (const glm::vec4& e : table.entries) densest = std::max(densest, double(e.a));
  return kEscapeRate * densest;
}

}  // namespace vkvol::diffusion

namespace vkvol {

// The indirect light's parameters a frame uses: the transfer function's own, or for the physical
// model the blur diffusion gives (a distance-rule blur of rate blur_rate per unit distance).
inline IndirectLight effective_indirect(const IndirectLight& indirect, const TransferTable& table, double g) {
  if (indirect.model != IndirectModel::Physical) return indirect;
  IndirectLight derived = indirect;
  derived.rule = BlurRule::Distance;
  derived.blur_reference_distance = 1.0;
  derived.blur_angle_deg = 2.0 * glm::degrees(std::atan(std::sqrt(diffusion::blur_rate(table, g))));
  return derived;
}

}  // namespace vkvol
