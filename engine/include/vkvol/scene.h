// Scene file: everything one render needs, as JSON. CLI flags override its values.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vkvol/camera.h"
#include "vkvol/image.h"
#include "vkvol/light.h"
#include "vkvol/math.h"
#include "vkvol/render_settings.h"
#include "vkvol/result.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume_io.h"
#include "vkvol/volume_view.h"

namespace vkvol {

// The six sides of the volume a camera can face: the patient's for an oriented volume
// (Volume::anatomy), the box's along its axes for any. "anterior" is seen from the front, "+x"
// from the +x side.
enum class View { Anterior, Posterior, Left, Right, Superior, Inferior, PlusX, MinusX, PlusY, MinusY, PlusZ, MinusZ };
Result<View> parse_view(std::string_view name);  // "anterior", ..., "+x", "-z"
const char* to_string(View view);
bool is_anatomical(View view);

// Camera as written in a scene. What faces the volume, first given first: an explicit look-at
// (`position`), a view direction (fitted to the box), a named view; with none, an oriented volume
// is seen from the front (anterior) with superior up and any other along default_direction()
// with +y up.
struct CameraSpec {
  Projection projection = Projection::Perspective;
  std::optional<glm::dvec3> direction;  // the direction the camera looks along (fit mode)
  std::optional<View> view;
  std::optional<glm::dvec3> position;   // explicit look-at when set
  std::optional<glm::dvec3> target;
  // Unset: the view's own (superior for the patient's sides, anterior looking down or up at them;
  // +z for the x and y sides of the box, +y for its z sides and the default direction).
  std::optional<glm::dvec3> up;
  double fov_y_deg = 30.0;
  std::optional<double> ortho_height;
  double near_plane = 0.0, far_plane = 0.0;

  static glm::dvec3 default_direction() { return {-0.4, -0.5, -1.0}; }

  // A concrete camera for a volume box, image aspect and patient frame. Fails for a patient view
  // (anterior, ...) of a volume without a frame.
  Result<Camera> resolve(const Box& box, double aspect,
                         const std::optional<AnatomicalFrame>& anatomy = std::nullopt) const;
};

// The render settings of a scene that does not say: lit (half-angle, so shadows give depth), the
// buffer precision the device does best (Precision::Auto: 32f on lavapipe, whose 32f buffers cost
// what 16f's do but add no rounding), pre-integration where the plan finds the transfer function
// sharp enough for it to pay. RenderSettings{} itself stays the engine's plain default
// (view-aligned, 16f, no pre-integration).
RenderSettings scene_render_defaults();

struct Scene {
  std::string volume = "demo:cloud";          // path or demo:NAME
  LoadOptions load;
  // The transfer function: this one, else the preset named, else the default for the data
  // (vkvol/presets.h); then moved onto the window when one is given.
  std::optional<TransferFunction> transfer_function;
  std::string preset;
  std::optional<glm::dvec2> window_level;     // (window, level)
  // Replaces the chosen transfer function's surface shading (weight, gradient ramp) when set:
  // how a preset or the default gets surfaces (`--surface`).
  std::optional<SurfaceShading> surface;
  // Replaces the transfer function's indirect model (--indirect).
  std::optional<IndirectModel> indirect_model;
  CameraSpec camera;
  RenderSettings render = scene_render_defaults();
  std::string output;                         // .png or .exr; empty: the CLI's -o is required
  bool exr_float = false;                     // EXR pixels as 32-bit float instead of half
  std::vector<Light> lights;                  // none: a lit technique gets camera_key_light()
  // A crop box in voxel indices (inclusive, fractions allowed), made world units for the volume
  // by resolve_scene; render.crop is the world-unit form. At most one of the two is set.
  std::optional<CropBox> crop_voxels;
  std::vector<std::string> warnings;          // from reading it (what an imported file asks for that vkvol ignores)
};

// A scene made concrete for its volume and image size.
struct ResolvedScene {
  TransferFunction tf;
  std::string tf_source;  // what chose it: "the scene", "preset ct-bone", "default ct-bone: <why>"
  Camera camera;
  std::vector<Light> lights;  // as the scene gives them (camera-space lights stay so)
  RenderSettings settings;    // the scene's, a voxel crop made world units
};
// The camera frames visible_bounds(volume, tf) within the crop box, so what the transfer function
// hides (background, air, a head rest below its threshold) or the crop removes takes no room in
// the picture.
Result<ResolvedScene> resolve_scene(const Scene& scene, const Volume& volume);
// The same for a volume in the application's memory, given its histogram (Histogram::of(view),
// which the caller keeps for the next frame: it costs several passes over the voxels).
Result<ResolvedScene> resolve_scene(const Scene& scene, const VolumeView& volume, const Histogram& histogram);

// What resolving a scene needs of its volume, for one no process holds whole (a brick of it each,
// vkvol/distributed.h): its box, grid and orientation, its histogram where the scene leaves the
// transfer function to the data, and the box a transfer function makes visible.
struct VolumeFacts {
  Box bounds;
  glm::dvec3 origin{0.0}, spacing{1.0};
  std::optional<AnatomicalFrame> anatomy;
  const Histogram* histogram = nullptr;  // null: the scene must give its transfer function
  std::function<Box(const TransferFunction&)> visible_bounds;
};
Result<ResolvedScene> resolve_scene(const Scene& scene, const VolumeFacts& facts);
// Whether resolving the scene reads the volume's histogram (a default or data-relative transfer
// function, or window/level).
bool scene_needs_histogram(const Scene& scene);

// The part of the volume's box that `tf` makes visible: the voxels with non-zero opacity, grown
// by one voxel for interpolation; the whole box when none is. One pass over the voxels.
Box visible_bounds(const Volume& volume, const TransferFunction& tf);
Box visible_bounds(const VolumeView& volume, const TransferFunction& tf);
// The same with the transfer function baked over [value_min, value_max] (a brick's, over the
// whole volume's range), and nothing when no voxel is visible.
std::optional<Box> visible_part(const VolumeView& volume, const TransferFunction& tf, double value_min,
                                double value_max);

// Parses a scene. Relative paths inside it are resolved against `base_dir`. Unknown keys and bad
// values are errors naming the key and `source`.
Result<Scene> parse_scene_json(std::string_view text, std::string_view source,
                               const std::string& base_dir);
Result<Scene> load_scene_file(const std::string& path);

}  // namespace vkvol
