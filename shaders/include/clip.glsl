// The kept part of a sample's slab: a slice sample stands for the ray's path of length `path`
// centred on it, and a clip plane through that path keeps only the part on its inner side. Weighting
// the sample's optical depth by that fraction makes a cut end the medium where the plane is,
// not at the nearest slice (which would leave a first-order error and visible stripes on the cut
// face). Of several planes the most cutting one counts.
//
// The includer defines VKVOL_CLIP as its uniform's ClipParams (e.g. params.clip) after declaring
// the uniform: passing the block as a function argument would copy it for every fragment.
#ifndef VKVOL_CLIP_GLSL
#define VKVOL_CLIP_GLSL

// How many of the planes apply: a specialization constant, so a frame without clipping runs none
// of this.
layout(constant_id = 1) const int kClipHalfSpaces = 0;

float kept_fraction(vec3 p, vec3 dir, float path) {
  float kept = 1.0;
  for (int i = 0; i < kClipHalfSpaces; ++i) {
    vec4 plane = VKVOL_CLIP.planes[i];
    float distance = dot(plane.xyz, p) + plane.w;
    float half_reach = 0.5 * path * abs(dot(plane.xyz, dir));  // how far the path leans across it
    kept = min(kept, half_reach > 1e-12 ? clamp(0.5 + 0.5 * distance / half_reach, 0.0, 1.0) : step(0.0, distance));
  }
  return kept;
}

// A brick of a larger volume (vkvol/bricks.h) draws the whole volume's slice polygons and keeps
// the samples in its half-open box. Every brick interpolates the same polygons, so a sample's
// position has the same bits in each and exactly one brick takes it, even on a shared face; the
// renders then compose to the single-process image. Off: a frame of the whole volume.
layout(constant_id = 5) const bool kBrickPart = false;

bool outside_brick(vec3 p) {
  return kBrickPart && (any(lessThan(p, VKVOL_CLIP.brick_min.xyz)) || any(greaterThanEqual(p, VKVOL_CLIP.brick_max.xyz)));
}

#endif
