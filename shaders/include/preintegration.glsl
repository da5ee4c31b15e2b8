// Pre-integrated classification (engine/src/scene/preintegrated_table.h): a slab classified from
// the table of transfer-function averages between its front and back samples instead of from
// one sample at its centre.
#ifndef VKVOL_PREINTEGRATION_GLSL
#define VKVOL_PREINTEGRATION_GLSL
#include "optics.glsl"

// A specialization constant: a frame that does not pre-integrate fetches once per slab.
layout(constant_id = 2) const bool kPreintegrated = false;

// The premultiplied (rgb, α) of a slab of length `len` whose averages are e = ((σc)‾, σ̄):
// α = 1 − exp(−σ̄·len), colour (σc)‾/σ̄ · α; α/σ̄ tends to len as σ̄ → 0.
vec4 preintegrated_slab(vec4 e, float len) {
  float a = alpha_from_extinction(e.a, len);
  float weight = e.a > 0.0 ? a / e.a : max(len, 0.0);
  return vec4(e.rgb * weight, a);
}

#endif
