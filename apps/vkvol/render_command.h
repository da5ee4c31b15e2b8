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
#include "vkvol/scene.h"
#include "vkvol/volume.h"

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
  std::optional<double> ortho_height;        // --ortho-height
  bool ortho = false;
  std::optional<glm::dvec4> background;
  std::optional<Precision> precision;
  std::optional<Preintegration> preintegration;
  bool exr_float = false;
  std::string device;                          // empty: the engine's choice
  bool validate = false;
  std::optional<glm::ivec3> bricks;            // --bricks: sort-last, brick after brick (or per rank)
  std::optional<int> texture_limit;            // --texture-limit: bricks no larger than this a side
  bool distributed = false;                    // --distributed: one brick per MPI rank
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

// A scene ready to render, the same for `render` and `view`: the scene file (or volume) with the
// flags applied, its volume loaded, and its transfer function, camera and lights resolved for it.
struct LoadedScene {
  Scene scene;  // the flags applied; `lights` and `render` as resolved (a voxel crop in world units)
  Volume volume;
  ResolvedScene resolved;
};
// In two steps, so a command can check its outputs before a large volume loads. Each prints its
// error and returns the exit status when the command must end there.
// 1. The scene file or volume named by the options, with every flag applied and checked.
std::optional<int> read_scene(const RenderOptions& options, const std::string& command, Scene& scene);
// 2. Its volume loaded (with a progress line unless --quiet) and the scene resolved for it.
std::optional<int> load_scene_volume(const RenderOptions& options, const Scene& scene, LoadedScene& out);

// Everything about an output path that can fail (extension, directory, permissions), checked
// before the slow work starts.
Result<void> check_output_path(const std::string& path);
// `pattern` with its one printf-style integer conversion (%d, %3d, %03d) replaced by `frame`;
// "%%" is a percent sign. Any other use of % is an error, so a typo does not overwrite one file
// N times.
Result<std::string> frame_path(const std::string& pattern, int frame);

// The flag table, bound to `options`.
Command render_command(RenderOptions& options);
int run_render(std::span<const std::string> args);
// vkvol render --distributed: this process's part of an MPI job (distributed_command.cpp).
int render_distributed_job(const RenderOptions& options);

}  // namespace vkvol::cli
