#version 460
// Eye pass of half-angle slicing: single scattering of the light that reached this slice.
//   colour = α_eye · c · p(θ) · L · T_light,   α_eye = 1 − exp(−σ·d/|h·v|)
// With surface shading (the transfer function's surface weight > 0), p(θ) becomes the mix
// (1 − S)·p(θ) + S·f_s of surface.glsl.
// T_light is read from the light buffer (the slices before this one) times half of this slice's
// own attenuation, so each slice is lit at its midpoint (second-order in d).
// Pre-integrated, σ and c are the slab's averages along the eye ray (σ̄ and (σc)‾/σ̄), and the
// half slab towards the light is attenuated by the same σ̄.
#extension GL_GOOGLE_include_directive : require
#include "half_angle_common.glsl"
#include "surface.glsl"

layout(constant_id = 0) const bool kSurface = false;  // off: no gradient fetch, S = 0

layout(location = 0) in vec3 world;
layout(location = 1) in vec4 light_clip;  // slice_half_eye.vert
layout(location = 2) in vec3 texel;
layout(location = 3) flat in int slice;
layout(location = 0) out vec4 out_color;

const float kInvFourPi = 0.07957747154594767;

// Henyey–Greenstein phase function; cos_theta between the light's travel and the scattered ray.
float phase(float cos_theta, float g) {
  float denom = 1.0 + g * g - 2.0 * g * cos_theta;
  return kInvFourPi * (1.0 - g * g) / (denom * sqrt(denom));
}

void main() {
  if (outside_brick(world)) discard;
  vec3 eye_dir = kPerspectiveEye ? normalize(world - params.eye_perspective.xyz) : params.view_axis.xyz;
  float len = kept_path(world, eye_dir);
  // (c, σ) of the centre sample, or the slab's ((σc)‾, σ̄); either way (c·α, α) below.
  vec4 entry = kPreintegrated ? classify_slab(world, eye_dir, slab_path(eye_dir)) : classify_texel(texel);
  float sigma = entry.a;
  vec4 slab = kPreintegrated ? preintegrated_slab(entry, len) : vec4(entry.rgb, 1.0) * alpha_from_extinction(sigma, len);
  float a = slab.a;

  vec3 l = light_direction(world);
  vec2 light_uv = light_clip.xy / light_clip.w * 0.5 + 0.5;
  float reached = 1.0 - (kLightHistory ? texture(light_history, vec3(light_uv * params.history_map.xy + params.history_map.zw,
                                                                     float(slice) - params.history_slice.x)).r
                                       : texture(light_tex, light_uv).r);
  float transmittance = clamp(reached, 0.0, 1.0) * exp(-0.5 * sigma * kept_light_path(world, l));

  vec3 radiance = params.light_radiance_phase_g.rgb;
  if (kPointLight) {
    vec3 to_light = params.light_vector.xyz - world;
    radiance /= max(dot(to_light, to_light), 1e-12);  // intensity / r²
  }
  float shading = phase(dot(l, -eye_dir), params.light_radiance_phase_g.w);
  if (kSurface) {
    shading = surface_shading(shading, texture(gradient_tex, texel), l, eye_dir, params.surface, params.surface_specular.x);
  }
  out_color = vec4(slab.rgb * shading * radiance * transmittance, a);
}
