// Optical helpers shared by the slice shaders.
#ifndef VKVOL_OPTICS_GLSL
#define VKVOL_OPTICS_GLSL

// α = 1 − exp(−σ·Δ). For small optical depth the subtraction cancels in float (1e-8 → 0), so a
// Taylor series is used below 0.1 (truncation < 1.4e-8 relative), exp above.
float alpha_from_extinction(float sigma, float path_length) {
  float x = max(sigma * path_length, 0.0);
  if (x < 0.1) return x * (1.0 - x * (1.0 / 2.0) * (1.0 - x * (1.0 / 3.0) * (1.0 - x * (1.0 / 4.0) * (1.0 - x * (1.0 / 5.0)))));
  return 1.0 - exp(-x);
}

#endif
