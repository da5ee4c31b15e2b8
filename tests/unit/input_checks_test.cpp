// The shared mechanisms behind the hostile-input fixes, below the CLI: reading only regular files
// within a size limit, strict JSON, printable messages, and the checks cameras and lights pass
// before any renderer uses them.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "scene/frame_validation.h"
#include "test_support.h"
#include "util/file_input.h"
#include "vkvol/scene.h"
#include "vkvol/transfer_function.h"

namespace vkvol {
namespace {

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(InputFile, OnlyRegularFilesAreOpened) {
  test::TempDir dir;
  ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0600), 0);
  auto fifo = util::InputFile::open(dir.file("fifo"), "volume");  // would block without O_NONBLOCK
  ASSERT_FALSE(fifo.ok());
  EXPECT_NE(fifo.error().message.find("FIFO"), std::string::npos) << fifo.error().message;
  auto directory = util::InputFile::open(dir.path().string(), "scene file");
  ASSERT_FALSE(directory.ok());
  EXPECT_NE(directory.error().message.find("a directory"), std::string::npos);
  auto device = util::InputFile::open("/dev/zero", "volume");
  ASSERT_FALSE(device.ok());
  EXPECT_NE(device.error().message.find("character device"), std::string::npos);
  EXPECT_TRUE(util::require_regular_file(dir.path().string(), "DICOM series", true).ok());
  EXPECT_FALSE(util::require_regular_file(dir.file("fifo"), "volume").ok());
}

TEST(InputFile, ReadsAreExactOrFailNamingTheShortfall) {
  test::TempDir dir;
  write_file(dir.path() / "f", "0123456789");
  auto file = util::InputFile::open(dir.file("f"), "volume");
  ASSERT_TRUE(file.ok());
  EXPECT_EQ(file->size(), 10u);
  std::byte buf[4];
  ASSERT_TRUE(file->read_exact(6, buf).ok());
  EXPECT_EQ(char(buf[0]), '6');
  auto past = file->read_exact(8, buf);
  ASSERT_FALSE(past.ok());
  EXPECT_NE(past.error().message.find("truncated"), std::string::npos);
  EXPECT_EQ(*file->read_text(3, 100), "3456789");
}

TEST(TextFiles, SizeLimitAndNulBytes) {
  test::TempDir dir;
  write_file(dir.path() / "big.json", std::string(2000, ' '));
  auto big = util::read_text_file(dir.file("big.json"), "scene file", 1000);
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.error().message.find("over the limit of 1000 bytes"), std::string::npos) << big.error().message;
  write_file(dir.path() / "nul.json", std::string("{}\0{}", 5));
  auto nul = util::read_text_file(dir.file("nul.json"), "scene file");
  ASSERT_FALSE(nul.ok());
  EXPECT_NE(nul.error().message.find("NUL byte at offset 2"), std::string::npos);
}

TEST(StrictJson, RepeatedKeysAreErrorsAtAnyDepth) {
  EXPECT_TRUE(parse_scene_json(R"({"slices": 8, "camera": {"fov_deg": 20}})", "s.json", ".").ok());
  for (const char* text : {R"({"slices": 8, "slices": 8})", R"({"camera": {"fov_deg": 20, "fov_deg": 20}})",
                           R"({"lights": [{"intensity": 1}, {"intensity": 2, "intensity": 3}]})"}) {
    auto s = parse_scene_json(text, "s.json", ".");
    ASSERT_FALSE(s.ok()) << text;
    EXPECT_NE(s.error().message.find("appears twice"), std::string::npos) << s.error().message;
  }
  // The same key in two different objects is fine.
  EXPECT_TRUE(parse_scene_json(R"({"lights": [{"intensity": 1}, {"intensity": 2}]})", "s.json", ".").ok());
  auto tf = TransferFunction::from_json(R"({"reference_length": 1, "reference_length": 2, "points": []})", "t.json");
  ASSERT_FALSE(tf.ok());
  auto nul = parse_scene_json(std::string("{}\0{\"slices\": 0}", 16), "s.json", ".");
  ASSERT_FALSE(nul.ok());
  EXPECT_NE(nul.error().message.find("NUL"), std::string::npos);
}

TEST(Printable, EscapesControlsAndInvalidUtf8AndIsIdempotent) {
  EXPECT_EQ(printable("plain text / 1.5"), "plain text / 1.5");
  EXPECT_EQ(printable("a\x1b[31mb\r\n"), "a\\x1b[31mb\\x0d\\x0a");
  EXPECT_EQ(printable("σ = 1 – Ω"), "σ = 1 – Ω");      // valid UTF-8 passes
  EXPECT_EQ(printable("\xc2\x9b" "2J"), "\\xc2\\x9b2J");  // C1 control (CSI) as UTF-8
  EXPECT_EQ(printable("\xff\xfe"), "\\xff\\xfe");
  EXPECT_EQ(printable("\xe2\x82"), "\\xe2\\x82");       // truncated sequence
  const std::string once = printable("x\x07y\xc0\xaf");
  EXPECT_EQ(printable(once), once);
}

Box unit_box() { return Box{glm::dvec3(-1.0), glm::dvec3(1.0)}; }

TEST(CameraValidation, DegenerateCamerasNameTheirField) {
  const Box box = unit_box();
  const Camera good = Camera::fit(box, {0, 0, -1}, Projection::Perspective, 1.0);
  EXPECT_TRUE(good.validate(box).ok());
  auto expect_bad = [&](Camera c, const char* field) {
    auto r = c.validate(box);
    ASSERT_FALSE(r.ok()) << field;
    EXPECT_NE(r.error().message.find(field), std::string::npos) << r.error().message;
  };
  Camera c = good;
  c.target = c.position;
  expect_bad(c, "position and target");
  c = good;
  c.up = glm::dvec3(0.0);
  expect_bad(c, "up");
  c = good;
  c.up = c.target - c.position;
  expect_bad(c, "parallel");
  c = good;
  c.position.x = std::numeric_limits<double>::quiet_NaN();
  expect_bad(c, "position");
  for (double fov : {0.0, 180.0, -5.0}) {
    c = good;
    c.fov_y_deg = fov;
    expect_bad(c, "fov_deg");
  }
  c = good;
  c.near_plane = 5.0, c.far_plane = 1.0;
  expect_bad(c, "far");
  c = good;
  c.position *= 1e9;
  expect_bad(c, "eye");
  const Camera ortho = Camera::fit(box, {0, 0, -1}, Projection::Orthographic, 1.0);
  EXPECT_TRUE(ortho.validate(box).ok());
  for (double h : {0.0, 1e20, 1e-300, std::numeric_limits<double>::infinity()}) {
    c = ortho;
    c.ortho_height = h;
    expect_bad(c, "ortho_height");
  }
}

TEST(LightValidation, RangesAndTypes) {
  EXPECT_TRUE(Light{}.validate().ok());
  Light l;
  l.intensity = 1e308;
  EXPECT_FALSE(l.validate().ok());
  l = Light{};
  l.color = glm::dvec3(std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(l.validate().ok());
  l = Light{};
  l.direction = glm::dvec3(0.0);
  EXPECT_FALSE(l.validate().ok());
  l.type = LightType::Point;  // a point light has no direction to check
  EXPECT_TRUE(l.validate().ok());
  l.type = static_cast<LightType>(7);
  EXPECT_FALSE(l.validate().ok());
  l = Light{};
  l.intensity = 1e20, l.color = glm::dvec3(1e20);
  EXPECT_FALSE(l.validate().ok()) << "the product is bounded too";
}

TEST(FrameValidation, NamesTheLightByIndex) {
  const Box box = unit_box();
  const Camera camera = Camera::fit(box, {0, 0, -1}, Projection::Perspective, 1.0);
  Light bad;
  bad.intensity = -1.0;
  const Light lights[] = {Light{}, bad};
  auto r = validate_frame(box, TransferFunction{}, camera, lights, RenderSettings{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("lights[1].intensity", 0), 0u) << r.error().message;
  RenderSettings s;
  s.background.r = 1e308;
  EXPECT_FALSE(validate_frame(box, TransferFunction{}, camera, {}, s).ok());
}

}  // namespace
}  // namespace vkvol
