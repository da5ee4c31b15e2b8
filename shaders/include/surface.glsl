// Surface shading (Kniss et al. 2002 eq. 4, without g): (1 − S)·phase + S·f_s, S from the gradient
// magnitude (weight · smoothstep(low, high, |∇f|)) and f_s a normalised two-sided Blinn–Phong (a
// volume's gradient has no preferred side). Shared by the half-angle and translucent eye passes.
#ifndef VKVOL_SURFACE_GLSL
#define VKVOL_SURFACE_GLSL

// `gradient`: (∇f, |∇f|) from the gradient volume; `surface`: (weight, low, high, shininess);
// `l` the direction light travels, `eye_dir` the eye ray's.
float surface_shading(float phase, vec4 gradient, vec3 l, vec3 eye_dir, vec4 surface, float specular_coefficient) {
  const float kInvPi = 0.3183098861837907;
  float ramp = surface.z > surface.y ? smoothstep(surface.y, surface.z, gradient.w) : step(surface.y, gradient.w);
  float s = surface.x * ramp;
  vec3 n = gradient.w > 0.0 ? gradient.xyz / gradient.w : vec3(0.0);
  vec3 to_light = -l, to_eye = -eye_dir;
  float diffuse = kInvPi * abs(dot(n, to_light));
  float shininess = surface.w;
  float specular = specular_coefficient * (shininess + 8.0) / (8.0 * 3.14159265358979) *
                   pow(abs(dot(n, normalize(to_light + to_eye))), shininess);
  return (1.0 - s) * phase + s * (diffuse + specular);
}

#endif
