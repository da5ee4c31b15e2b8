// Scene file: everything one render needs, as JSON. CLI flags override its values.
#pragma once

#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vkvol/camera.h"
#include "vkvol/image.h"
#include "vkvol/light.h"
#include "vkvol/render_settings.h"
#include "vkvol/result.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume_io.h"

namespace vkvol {

// Camera as written in a scene: either a view direction (fitted to the volume) or an explicit
// look-at.
struct CameraSpec {
  Projection projection = Projection::Perspective;
  glm::dvec3 direction{-0.4, -0.5, -1.0};   // direction the camera looks along (fit mode)
  std::optional<glm::dvec3> position;       // explicit look-at when set
  std::optional<glm::dvec3> target;
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fov_y_deg = 30.0;
  std::optional<double> ortho_height;
  double near_plane = 0.0, far_plane = 0.0;

  // Resolves to a concrete camera for a volume box and image aspect.
  Camera resolve(const Box& box, double aspect) const;
};

struct Scene {
  std::string volume = "demo:cloud";          // path or demo:NAME
  LoadOptions load;
  std::optional<TransferFunction> transfer_function;  // none: the default for the data range
  CameraSpec camera;
  RenderSettings render;
  std::string output;                         // .png or .exr; empty: the CLI's -o is required
  bool exr_float = false;                     // EXR pixels as 32-bit float instead of half
  std::vector<Light> lights;
};

// Parses a scene. Relative paths inside it are resolved against `base_dir`. Unknown keys and bad
// values are errors naming the key and `source`.
Result<Scene> parse_scene_json(std::string_view text, std::string_view source,
                               const std::string& base_dir);
Result<Scene> load_scene_file(const std::string& path);

}  // namespace vkvol
