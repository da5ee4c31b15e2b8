// `vkvol render`: a scene file or a volume, flags that override it, images out.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flags.h"
#include "transfer_flags.h"
#include "volume_flags.h"
#include "vkvol/light.h"
#include "vkvol/reference.h"
#include "vkvol/render_settings.h"

namespace vkvol::cli {

// What the command line says. Every override is optional so "not given" differs from "given the
// default"; the scene (or the built-in defaults) fill the rest.
struct RenderOptions {
  std::string input;                           // positional SCENE.json or VOLUME
  std::optional<std::string> volume;           // --volume
  TransferFlags transfer;                      // --tf, --window, --level
  std::optional<Technique> technique;
  std::optional<int> slices;
  std::optional<int> supersample;
  std::optional<double> sample_distance;
  std::optional<double> error_target;          // --error: relative RMSE
  std::optional<glm::ivec2> size;
  std::optional<glm::dvec3> camera_dir, camera_pos, camera_target, camera_up;
  std::optional<View> view;
  std::optional<double> fov_deg;
  bool ortho = false;
  std::optional<glm::dvec4> background;
  std::optional<Precision> precision;
  std::optional<Preintegration> preintegration;
  bool exr_float = false;
  std::string device;                          // empty: the engine's choice
  bool validate = false;
  bool reference = false;                      // the CPU renderer instead of the GPU
  double reference_step = 0.0;                 // 0: the reference's default
  int reference_light_rays = ReferenceOptions{}.light_rays;
  int path_trace = 0;                          // --path-trace SPP: multiple scattering on the CPU; 0: off
  int path_depth = 0;                          // its scattering events per path; 0: unlimited
  bool quiet = false;
  bool progress_now = false;                   // --progress: no half-second delay
  bool explain = false, explain_only = false, no_prune = false;
  std::optional<double> termination_opacity;
  std::optional<CropBox> crop, crop_voxels;    // --crop (world), --crop-voxels
  std::vector<ClipPlane> clip_planes;          // --clip, repeatable; replaces the scene's
  std::vector<std::string> outputs;            // -o, repeatable; empty: the scene's "output"
  // --orbit N: N frames turning the camera about the target (a turntable), in one process.
  std::optional<int> orbit;
  std::string orbit_axis = "up";               // up (the camera's), x, y or z (world)
  double orbit_degrees = 360.0;
  bool orbit_fixed_lights = false;             // world-space lights stay (default: they turn too)

  // The light: any of these replaces the scene's first light (or the default one).
  std::optional<glm::dvec3> light_dir, light_camera_dir, light_pos, light_color;
  std::optional<double> light_intensity;
  std::optional<glm::ivec2> light_buffer;
  std::optional<double> phase_g;

  VolumeFlags volume_flags;

  // The light flags given, for the warning when a technique ignores them.
  std::vector<std::string> light_flags_given;
};

// The flag table, bound to `options`.
Command render_command(RenderOptions& options);
int run_render(std::span<const std::string> args);

}  // namespace vkvol::cli
