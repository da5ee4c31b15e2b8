// Lights for the illumination techniques (half-angle shadows and later translucency).
//
// Conventions: a directional light's `direction` is the direction the light *travels* (from the
// light into the scene). Its radiometric meaning is irradiance: a surface facing the light
// receives `color · intensity` (1 = unit irradiance). A point light emits intensity
// `color · intensity` per steradian, so the irradiance at distance r is that over r².
// Intensities above 1 are normal (HDR).
#pragma once

#include <span>
#include <vector>

#include "vkvol/camera.h"
#include "vkvol/limits.h"
#include "vkvol/math.h"
#include "vkvol/result.h"

namespace vkvol {

enum class LightType { Directional, Point };
// World: direction and position are world coordinates. Camera: they are in the camera's frame
// (x right, y up, z towards the viewer, origin at the eye), so the light turns with the view.
enum class LightSpace { World, Camera };

struct Light {
  LightType type = LightType::Directional;
  glm::dvec3 direction{0.0, -1.0, 0.0};  // directional: the direction the light travels
  glm::dvec3 position{0.0};              // point: its position
  glm::dvec3 color{1.0};                 // linear RGB, >= 0
  double intensity = 1.0;                // >= 0, scales color
  LightSpace space = LightSpace::World;

  bool operator==(const Light&) const = default;

  // A known type, finite vectors (a non-zero direction for a directional light), colour and
  // intensity in [0, kMaxRadiance]; the error names the field.
  Result<void> validate() const;
};

// The light in world space as `camera` sees it (a world light is returned unchanged). The engine
// and the reference renderer take lights in either space and convert them with this.
Light light_in_world(const Light& light, const Camera& camera);
std::vector<Light> lights_in_world(std::span<const Light> lights, const Camera& camera);

// The key light a lit scene gets when it names none: white, irradiance 4π (unshadowed isotropic
// single scattering then returns the reflective colour), fixed to the camera and coming from the
// viewer's upper left, 38° off the view axis, so every view is lit and shadows fall down and right.
Light camera_key_light();

}  // namespace vkvol
