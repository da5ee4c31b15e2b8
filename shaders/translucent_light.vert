#version 460
// The light pass's full-viewport triangle. Each vertex carries where its light ray meets this
// slice's plane, as a homogeneous point: that point is linear in screen space, so interpolated
// without perspective it is exact at every texel, and the fragment shader needs one divide
// instead of building and intersecting a ray. The signed distances of the ray's near and far
// points to the plane are linear too: the light reaches the crossing only when they differ in sign
// (a point light's ray meets the plane behind the light otherwise; rasterised polygons are
// clipped there, so half-angle's light pass never sees such points either).
#extension GL_GOOGLE_include_directive : require
#include "translucent_params.h"

layout(set = 0, binding = 2, std140) uniform Params { TranslucentParams params; };
layout(push_constant) uniform Push { LightSlicePush slice; };

layout(location = 0) noperspective out vec4 out_plane_point;
layout(location = 1) noperspective out vec2 out_plane_sides;  // π·N, π·F

void main() {
  vec2 ndc = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2) * 2.0 - 1.0;
  vec4 near_h = params.inv_light_view_proj * vec4(ndc, 0.0, 1.0);
  vec4 far_h = params.inv_light_view_proj * vec4(ndc, 1.0, 1.0);
  // The line through homogeneous points N and F meets the plane π = (h, −offset) at
  // (π·F)·N − (π·N)·F: linear in N and F, which are linear in screen position.
  vec4 plane = vec4(slice.plane.xyz, -slice.plane.w);
  out_plane_sides = vec2(dot(plane, near_h), dot(plane, far_h));
  out_plane_point = out_plane_sides.y * near_h - out_plane_sides.x * far_h;
  gl_Position = vec4(ndc, 0.0, 1.0);
}
