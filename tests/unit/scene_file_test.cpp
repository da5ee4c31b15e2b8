#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.h"
#include "vkvol/scene.h"

namespace vkvol {
namespace {

Result<Scene> parse(const std::string& text, const std::string& base_dir = "") {
  return parse_scene_json(text, "scene.json", base_dir);
}

TEST(SceneFile, EmptyObjectGivesDefaults) {
  auto s = parse("{}");
  ASSERT_TRUE(s.ok()) << s.error().message;
  const Scene defaults;
  EXPECT_EQ(s->volume, defaults.volume);
  EXPECT_FALSE(s->transfer_function.has_value());
  EXPECT_EQ(s->render.slices, defaults.render.slices);
  EXPECT_EQ(s->render.width, defaults.render.width);
  EXPECT_FALSE(s->exr_float);
  EXPECT_TRUE(s->lights.empty());
  EXPECT_TRUE(s->output.empty());
}

TEST(SceneFile, PhaseAsymmetry) {
  auto s = parse(R"({"phase_g": 0.5})");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->render.phase_g, 0.5);
  auto bad = parse(R"({"phase_g": 1.0})");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("phase_g"), std::string::npos) << bad.error().message;
}

TEST(SceneFile, ParsesEveryKey) {
  auto s = parse(R"({
    "volume": {"source": "data/head.raw", "component": 1,
               "raw": {"dims": [4, 5, 6], "type": "uint16", "spacing": [0.5, 0.5, 2],
                       "origin": [1, 2, 3], "big_endian": true, "header_bytes": 16}},
    "transfer_function": {"reference_length": 0.25, "points": [{"value": 0}, {"value": 1, "alpha": 1}]},
    "camera": {"projection": "orthographic", "direction": [0, 0, -1], "position": [0, 0, 5],
               "target": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 45, "ortho_height": 3,
               "near": 0.5, "far": 20},
    "lights": [{"type": "point", "position": [1, 2, 3], "color": [1, 0.5, 0], "intensity": 2},
               {"type": "directional", "direction": [0, -1, 0]}],
    "technique": "view-aligned", "slices": 128, "sample_distance": 0.01,
    "image": {"width": 320, "height": 200}, "background": [0.1, 0.2, 0.3, 0],
    "precision": "32f", "output": "out/render.exr", "exr_pixel_type": "float"
  })",
                 "/scenes");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->volume, "/scenes/data/head.raw");
  EXPECT_EQ(s->load.component, 1);
  EXPECT_EQ(s->load.raw.dims, glm::ivec3(4, 5, 6));
  EXPECT_EQ(s->load.raw.type, "uint16");
  EXPECT_EQ(s->load.raw.spacing, glm::dvec3(0.5, 0.5, 2.0));
  EXPECT_EQ(s->load.raw.origin, glm::dvec3(1.0, 2.0, 3.0));
  EXPECT_TRUE(s->load.raw.big_endian);
  EXPECT_EQ(s->load.raw.header_bytes, 16u);
  ASSERT_TRUE(s->transfer_function.has_value());
  EXPECT_EQ(s->transfer_function->reference_length, 0.25);
  EXPECT_EQ(s->transfer_function->points.size(), 2u);
  EXPECT_EQ(s->camera.projection, Projection::Orthographic);
  ASSERT_TRUE(s->camera.position.has_value());
  EXPECT_EQ(*s->camera.position, glm::dvec3(0.0, 0.0, 5.0));
  EXPECT_EQ(s->camera.fov_y_deg, 45.0);
  EXPECT_EQ(s->camera.ortho_height.value_or(0.0), 3.0);
  EXPECT_EQ(s->camera.near_plane, 0.5);
  EXPECT_EQ(s->camera.far_plane, 20.0);
  ASSERT_EQ(s->lights.size(), 2u);
  EXPECT_EQ(s->lights[0].type, LightType::Point);
  EXPECT_EQ(s->lights[0].position, glm::dvec3(1.0, 2.0, 3.0));
  EXPECT_EQ(s->lights[0].intensity, 2.0);
  EXPECT_EQ(s->lights[1].type, LightType::Directional);
  EXPECT_EQ(s->render.slices, 128);
  EXPECT_EQ(s->render.sample_distance_world, 0.01);
  EXPECT_EQ(s->render.width, 320);
  EXPECT_EQ(s->render.height, 200);
  EXPECT_EQ(s->render.background, glm::dvec4(0.1, 0.2, 0.3, 0.0));
  EXPECT_EQ(s->render.precision, Precision::Float32);
  EXPECT_EQ(s->output, "/scenes/out/render.exr");
  EXPECT_TRUE(s->exr_float);
  EXPECT_TRUE(s->render.validate().ok());
}

TEST(SceneFile, DemoAndAbsolutePathsAreNotRebased) {
  auto demo = parse(R"({"volume": "demo:shell?n=16"})", "/scenes");
  ASSERT_TRUE(demo.ok());
  EXPECT_EQ(demo->volume, "demo:shell?n=16");
  auto abs = parse(R"({"volume": "/data/v.vti", "output": "/out/o.png"})", "/scenes");
  ASSERT_TRUE(abs.ok());
  EXPECT_EQ(abs->volume, "/data/v.vti");
  EXPECT_EQ(abs->output, "/out/o.png");
}

void expect_error(const std::string& text, ErrorCode code, const std::string& needle) {
  auto s = parse(text);
  ASSERT_FALSE(s.ok()) << text;
  EXPECT_EQ(s.error().code, code) << s.error().message;
  EXPECT_EQ(s.error().message.rfind("scene.json: ", 0), 0u) << s.error().message;
  EXPECT_NE(s.error().message.find(needle), std::string::npos) << s.error().message;
}

TEST(SceneFile, ErrorsNameTheKeyPathAndFile) {
  expect_error("{\"slices\": 3", ErrorCode::Parse, "invalid JSON");
  expect_error("[1]", ErrorCode::Parse, "object");
  expect_error(R"({"camera": {"fvo": 30}})", ErrorCode::Parse, "unknown key 'camera.fvo'");
  expect_error(R"({"sliecs": 30})", ErrorCode::Parse, "unknown key 'sliecs'");
  expect_error(R"({"slices": "many"})", ErrorCode::Parse, "'slices'");
  expect_error(R"({"slices": 2.5})", ErrorCode::Parse, "'slices' must be an integer");
  expect_error(R"({"slices": 0})", ErrorCode::InvalidArgument, "'slices'");
  expect_error(R"({"slices": 100000})", ErrorCode::InvalidArgument, "'slices'");
  expect_error(R"({"image": {"width": 0}})", ErrorCode::InvalidArgument, "'image.width'");
  expect_error(R"({"image": {"depth": 3}})", ErrorCode::Parse, "'image.depth'");
  expect_error(R"({"background": [0, 0, 0]})", ErrorCode::Parse, "'background'");
  expect_error(R"({"background": [0, 0, 0, 2]})", ErrorCode::InvalidArgument, "'background[3]'");
  expect_error(R"({"technique": "marching"})", ErrorCode::InvalidArgument, "'technique'");
  expect_error(R"({"precision": "64f"})", ErrorCode::InvalidArgument, "'precision'");
  expect_error(R"({"exr_pixel_type": "double"})", ErrorCode::InvalidArgument, "'exr_pixel_type'");
  expect_error(R"({"sample_distance": -1})", ErrorCode::InvalidArgument, "'sample_distance'");
  expect_error(R"({"volume": 3})", ErrorCode::Parse, "'volume'");
  expect_error(R"({"volume": {"component": 0}})", ErrorCode::Parse, "'volume.source'");
  expect_error(R"({"volume": {"source": "a.raw", "raw": {"dims": [4, 0, 4]}}})", ErrorCode::InvalidArgument,
               "'volume.raw.dims[1]'");
  expect_error(R"({"volume": {"source": "a.raw", "raw": {"type": "uint64"}}})", ErrorCode::InvalidArgument,
               "'volume.raw.type'");
  expect_error(R"({"volume": {"source": "a.raw", "raw": {"spacing": [1, -1, 1]}}})",
               ErrorCode::InvalidArgument, "'volume.raw.spacing[1]'");
  expect_error(R"({"camera": {"projection": "fisheye"}})", ErrorCode::InvalidArgument, "'camera.projection'");
  expect_error(R"({"camera": {"direction": [0, 0, 0]}})", ErrorCode::InvalidArgument, "'camera.direction'");
  expect_error(R"({"camera": {"fov_deg": 180}})", ErrorCode::InvalidArgument, "'camera.fov_deg'");
  expect_error(R"({"camera": {"near": 2, "far": 1}})", ErrorCode::InvalidArgument, "'camera.far'");
  expect_error(R"({"camera": {"position": [1, 1, 1], "target": [1, 1, 1]}})", ErrorCode::InvalidArgument,
               "'camera.target'");
  expect_error(R"({"lights": [{"type": "spot"}]})", ErrorCode::InvalidArgument, "'lights[0].type'");
  expect_error(R"({"lights": [{}, {"intensity": -1}]})", ErrorCode::InvalidArgument, "'lights[1].intensity'");
  expect_error(R"({"lights": [{"colour": [1, 1, 1]}]})", ErrorCode::Parse, "'lights[0].colour'");
  expect_error(R"({"transfer_function": {"points": [{"value": 0, "alpha": 2}]}})", ErrorCode::InvalidArgument,
               "'transfer_function.points[0].alpha'");
  expect_error(R"({"transfer_function": 7})", ErrorCode::Parse, "'transfer_function'");
}

TEST(SceneFile, LoadResolvesPathsAgainstTheSceneDirectory) {
  test::TempDir dir;
  std::filesystem::create_directory(dir.path() / "tfs");
  std::ofstream(dir.file("tfs/warm.json")) << R"({"points": [{"value": 5, "alpha": 0.5}]})";
  const std::string scene_path = dir.file("scene.json");
  std::ofstream(scene_path) << R"({"volume": "head.vti", "transfer_function": "tfs/warm.json",
                                   "output": "render.png"})";
  auto s = load_scene_file(scene_path);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(std::filesystem::path(s->volume), dir.path() / "head.vti");
  EXPECT_EQ(std::filesystem::path(s->output), dir.path() / "render.png");
  ASSERT_TRUE(s->transfer_function.has_value());
  EXPECT_EQ(s->transfer_function->points.at(0).value, 5.0);

  // A missing TF file named by the scene is reported under its own name.
  std::ofstream(scene_path) << R"({"transfer_function": "tfs/missing.json"})";
  auto missing_tf = load_scene_file(scene_path);
  ASSERT_FALSE(missing_tf.ok());
  EXPECT_EQ(missing_tf.error().code, ErrorCode::Io);
  EXPECT_NE(missing_tf.error().message.find("missing.json"), std::string::npos);

  auto missing = load_scene_file(dir.file("nope.json"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::Io);
  EXPECT_NE(missing.error().message.find("nope.json"), std::string::npos);
}

TEST(CameraSpec, ExplicitLookAtIsKeptVerbatim) {
  CameraSpec spec;
  spec.projection = Projection::Orthographic;
  spec.position = glm::dvec3(1.0, 2.0, 10.0);
  spec.target = glm::dvec3(0.5, 0.5, 0.5);
  spec.up = glm::dvec3(1.0, 0.0, 0.0);
  spec.fov_y_deg = 50.0;
  spec.ortho_height = 4.0;
  spec.near_plane = 0.25;
  spec.far_plane = 30.0;
  const Camera c = spec.resolve(Box{}, 1.5).value();
  EXPECT_EQ(c.projection, Projection::Orthographic);
  EXPECT_EQ(c.position, *spec.position);
  EXPECT_EQ(c.target, *spec.target);
  EXPECT_EQ(c.up, spec.up);
  EXPECT_EQ(c.fov_y_deg, 50.0);
  EXPECT_EQ(c.ortho_height, 4.0);
  EXPECT_EQ(c.near_plane, 0.25);
  EXPECT_EQ(c.far_plane, 30.0);
}

TEST(CameraSpec, ExplicitLookAtWithoutOrthoHeightUsesTheFittedOne) {
  Box box{{0.0, 0.0, 0.0}, {2.0, 1.0, 3.0}};
  CameraSpec spec;
  spec.projection = Projection::Orthographic;
  spec.position = glm::dvec3(1.0, 0.5, 20.0);  // target defaults to the box centre
  const Camera c = spec.resolve(box, 1.0).value();
  const Camera fitted = Camera::fit(box, glm::normalize(box.center() - *spec.position),
                                    Projection::Orthographic, 1.0, spec.fov_y_deg);
  EXPECT_EQ(c.target, box.center());
  EXPECT_EQ(c.position, *spec.position);
  EXPECT_EQ(c.ortho_height, fitted.ortho_height);
}

TEST(CameraSpec, FitModeLooksAlongTheDirectionAndAppliesOverrides) {
  Box box{{-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0}};
  CameraSpec spec;
  spec.direction = glm::dvec3(0.0, 0.0, -2.0);
  spec.projection = Projection::Orthographic;
  spec.ortho_height = 7.0;
  spec.near_plane = 0.5;
  const Camera c = spec.resolve(box, 2.0).value();
  EXPECT_NEAR(glm::dot(c.view_dir(), glm::dvec3(0.0, 0.0, -1.0)), 1.0, 1e-12);
  EXPECT_EQ(c.ortho_height, 7.0);
  EXPECT_EQ(c.near_plane, 0.5);
  EXPECT_EQ(c.projection, Projection::Orthographic);

  spec.target = glm::dvec3(0.5, 0.0, 0.0);
  const Camera aimed = spec.resolve(box, 2.0).value();
  EXPECT_EQ(aimed.target, *spec.target);
  EXPECT_NEAR(glm::dot(aimed.view_dir(), glm::dvec3(0.0, 0.0, -1.0)), 1.0, 1e-12);
}

// Crop and clip planes from a scene; a voxel crop becomes world units for the volume it is
// resolved with, and the camera frames what the crop keeps.
TEST(SceneFile, CropAndClipPlanes) {
  auto s = parse(R"({"crop_voxels": [2, 10, 0, 15, 4, 8], "clip_planes": [[0, 0, 2, -1], [1, 0, 0, 0]]})");
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_EQ(s->render.clip_planes.size(), 2u);
  EXPECT_EQ(s->render.clip_planes[0].normal, glm::dvec3(0, 0, 2));
  EXPECT_EQ(s->render.clip_planes[0].offset, -1.0);
  ASSERT_TRUE(s->crop_voxels.has_value());
  EXPECT_FALSE(s->render.crop.has_value());
  Volume v = Volume::create({16, 16, 16}, VoxelType::UInt8, glm::dvec3(0.5, 1.0, 2.0), glm::dvec3(-1.0)).value();
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) v.set_value(i, j, k, 100.0);
  auto r = resolve_scene(*s, v);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->settings.crop.has_value());
  EXPECT_EQ(r->settings.crop->min, glm::dvec3(-1.0 + 2 * 0.5, -1.0, -1.0 + 4 * 2.0));
  EXPECT_EQ(r->settings.crop->max, glm::dvec3(-1.0 + 10 * 0.5, -1.0 + 15.0, -1.0 + 8 * 2.0));
  EXPECT_LT(glm::length(r->camera.target - 0.5 * (r->settings.crop->min + r->settings.crop->max)), 1e-9)
      << "the camera looks at what the crop keeps";
  auto world = parse(R"({"crop": [0, 1, 0, 2, 0, 3]})");
  ASSERT_TRUE(world.ok()) << world.error().message;
  EXPECT_EQ(world->render.crop->max, glm::dvec3(1, 2, 3));
  for (const char* bad : {R"({"crop": [0, 1, 0, 1]})", R"({"crop": [0, 1, 2, 1, 0, 1]})",
                          R"({"clip_planes": [[1, 0, 0]]})", R"({"clip_planes": [[0, 0, 0, 1]]})",
                          R"({"clip_planes": [[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0]]})"})
    EXPECT_FALSE(parse(bad).ok()) << bad;
}

}  // namespace
}  // namespace vkvol
