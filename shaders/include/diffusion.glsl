// The physical indirect light's coefficients: the GLSL twin of engine/src/scene/diffusion.h (the
// derivation is there and in docs/MODEL.md). a: the albedo per channel, g: the phase asymmetry.
#ifndef VKVOL_DIFFUSION_GLSL
#define VKVOL_DIFFUSION_GLSL

const float kMinTransportRatio = 0.25;
const float kFluenceGain = 0.85;

// x = σ_tr/σ, at least kMinTransportRatio.
vec3 diffusion_ratio(vec3 a, float g) {
  a = clamp(a, 0.0, 1.0);
  return max(sqrt(3.0 * (1.0 - a) * (1.0 - a * g)), vec3(kMinTransportRatio));
}

// S: diffuse fluence created per unit optical depth of direct light (≥ 0: see diffusion.h).
vec3 diffusion_source(vec3 a, vec3 x, float g) {
  a = clamp(a, 0.0, 1.0);
  vec3 r = 3.0 * (1.0 - a * g);
  return max(kFluenceGain * (3.0 * a * (1.0 + g - a * g) * (r + 2.0) / (1.0 + x) - 6.0 * a * g * (1.0 - x)) / (r + 2.0 * x),
             vec3(0.0));
}

// K·(B − 1): the boundary's share of the fluence, in proportion to the direct light.
vec3 diffusion_boundary(vec3 a, vec3 x, float g) {
  a = clamp(a, 0.0, 1.0);
  vec3 r = 3.0 * (1.0 - a * g);
  return kFluenceGain * (6.0 * a * (1.0 + g - a * g) / (1.0 + x) - 6.0 * a * g) / (r + 2.0 * x);
}

// ∫_0^Δ e^{−σ s}·e^{−σ_tr (Δ − s)} ds per channel.
vec3 diffusion_step_source(float sigma, vec3 sigma_tr, float step) {
  vec3 d = sigma - sigma_tr;
  vec3 dl = d * step;
  vec3 inner = mix(-(exp(-dl) - 1.0) / d, step * (1.0 - 0.5 * dl), lessThan(abs(dl), vec3(1e-3)));
  return exp(-sigma_tr * step) * inner;
}

#endif
