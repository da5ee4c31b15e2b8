// Lights for the illumination techniques (half-angle shadows and later translucency).
//
// Conventions: a directional light's `direction` is the direction the light *travels* (from the
// light into the scene). Its radiometric meaning is irradiance: a surface facing the light
// receives `color · intensity` (1 = unit irradiance). A point light emits intensity
// `color · intensity` per steradian, so the irradiance at distance r is that over r².
// Intensities above 1 are normal (HDR).
#pragma once

#include <glm/glm.hpp>

#include "vkvol/limits.h"
#include "vkvol/result.h"

namespace vkvol {

enum class LightType { Directional, Point };

struct Light {
  LightType type = LightType::Directional;
  glm::dvec3 direction{0.0, -1.0, 0.0};  // directional: the direction the light travels
  glm::dvec3 position{0.0};              // point: world position
  glm::dvec3 color{1.0};                 // linear RGB, >= 0
  double intensity = 1.0;                // >= 0, scales color

  bool operator==(const Light&) const = default;

  // A known type, finite vectors (a non-zero direction for a directional light), colour and
  // intensity in [0, kMaxRadiance]; the error names the field.
  Result<void> validate() const;
};

}  // namespace vkvol
