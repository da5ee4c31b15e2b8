// Half-angle slicing geometry (Kniss et al. 2002; Real-Time Volume Graphics ch. 6): slices
// perpendicular to the half vector between the light direction and the view direction (or the
// inverted view direction past 90°), so one sweep serves both the eye and the light.
//
// Sign conventions: `view_dir` is the direction the camera looks along; `light_dir` is the
// direction light travels (from the light into the volume). Slices are always ordered front to
// back for the light, i.e. by increasing dot(p, axis).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

#include "slicing/slice_region.h"
#include "vkvol/camera.h"
#include "vkvol/light.h"
#include "vkvol/volume.h"

namespace vkvol::slicing {

struct HalfAngleSlicing {
  glm::dvec3 axis{0, 0, 1};       // h: unit slice normal, h·light_dir > 0
  bool eye_front_to_back = true;  // v·l ≥ 0: the eye composites front to back ("under")
  double spacing_world = 0.0;     // d, between planes along h
  std::vector<double> offsets;    // planes dot(h, p) = offset, increasing (light front to back)
};

// h = normalize(l + v) when v·l ≥ 0, else normalize(l − v). The spacing along h is chosen so the
// sampling distance along the (central) view ray is what was asked for: d = Δ_view·|h·v|, with
// Δ_view = `sample_distance_world` if > 0, else the box's depth range along v over `slices`.
// Since the angle between h and ±v is at most 45°, d ≥ Δ_view/√2: the slice count stays bounded
// as the light turns to face the camera. At most RenderSettings::kMaxSlices planes (d grows).
HalfAngleSlicing plan_half_angle_slices(const Box& box, glm::dvec3 view_dir, glm::dvec3 light_dir, int slices,
                                        double sample_distance_world);

// The direction light travels through the volume: a directional light's own, or from a point
// light towards the box centre (used for the slice axis).
glm::dvec3 light_travel_direction(const Light& light, const Box& box);

// The light's view of the volume: orthographic along the direction for a directional light,
// perspective from the position for a point light, fitted to the box's bounding sphere.
// A point light inside that sphere gets a 160° frustum (the part outside it is unshadowed).
CameraMatrices light_matrices(const Light& light, const Box& box);

SliceTriangles triangulate_planes(const SliceRegion& region, glm::dvec3 axis, const std::vector<double>& offsets);

}  // namespace vkvol::slicing
