#include "vkvol/light.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace vkvol {
namespace {

bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

}  // namespace

Result<void> Light::validate() const {
  const auto bad = [](const std::string& m) { return make_error(ErrorCode::InvalidArgument, "light: " + m); };
  if (type != LightType::Directional && type != LightType::Point) return bad("type has an unknown value");
  if (space != LightSpace::World && space != LightSpace::Camera) return bad("space has an unknown value");
  if (type == LightType::Directional && (!finite(direction) || !(glm::length(direction) > 0.0)))
    return bad("direction must be a finite, non-zero vector");
  if (type == LightType::Point && !finite(position)) return bad("position must be finite");
  static constexpr const char* kChannel[3] = {"r", "g", "b"};
  for (int c = 0; c < 3; ++c)
    if (!(color[c] >= 0.0 && color[c] <= kMaxRadiance))
      return bad(std::string("color.") + kChannel[c] + " must be in [0, " + text(kMaxRadiance) + "] (got " +
                 text(color[c]) + ")");
  if (!(intensity >= 0.0 && intensity <= kMaxRadiance))
    return bad("intensity must be in [0, " + text(kMaxRadiance) + "] (got " + text(intensity) + ")");
  if (!(intensity * std::max({color.r, color.g, color.b}) <= kMaxRadiance))
    return bad("intensity × color must be at most " + text(kMaxRadiance));
  return {};
}

Light light_in_world(const Light& light, const Camera& camera) {
  if (light.space == LightSpace::World) return light;
  // The camera's frame; a degenerate camera (caught by its own validation) leaves the light as is.
  const glm::dvec3 forward = camera.target - camera.position;
  const glm::dvec3 side = glm::cross(forward, camera.up);
  if (!(glm::length(forward) > 0.0) || !(glm::length(side) > 0.0)) return light;
  const glm::dvec3 back = -glm::normalize(forward), right = glm::normalize(side);
  const glm::dvec3 up = glm::cross(back, right);
  Light world = light;
  world.space = LightSpace::World;
  world.direction = right * light.direction.x + up * light.direction.y + back * light.direction.z;
  world.position = camera.position + right * light.position.x + up * light.position.y + back * light.position.z;
  return world;
}

std::vector<Light> lights_in_world(std::span<const Light> lights, const Camera& camera) {
  std::vector<Light> world;
  world.reserve(lights.size());
  for (const Light& l : lights) world.push_back(light_in_world(l, camera));
  return world;
}

Light camera_key_light() {
  Light light;
  light.space = LightSpace::Camera;
  light.direction = glm::normalize(glm::dvec3(0.5, -0.6, -1.0));  // travelling right, down and into the view
  light.intensity = 4.0 * 3.14159265358979323846;
  return light;
}

}  // namespace vkvol
