// Demo volumes: deterministic, resolution independent, in [0,1], and the Marschner–Lobb signal
// matches its formula.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

const char* kDemos[] = {"cloud", "marschner-lobb", "shell"};

TEST(DemoVolumes, DeterministicAndResolutionIndependent) {
  for (const char* name : kDemos) {
    SCOPED_TRACE(name);
    auto a = make_demo_volume(std::string("demo:") + name + "?n=33");
    auto b = make_demo_volume(std::string("demo:") + name + "?n=33");
    auto fine = make_demo_volume(std::string("demo:") + name + "?n=65");
    ASSERT_TRUE(a.ok() && b.ok() && fine.ok());
    ASSERT_EQ(std::memcmp(a->data(), b->data(), a->size_bytes()), 0);
    EXPECT_EQ(a->type(), VoxelType::Float32);
    EXPECT_DOUBLE_EQ(a->spacing().x, 2.0 / 32);
    EXPECT_DOUBLE_EQ(a->origin().x, -1.0);
    EXPECT_DOUBLE_EQ(a->bounds().max.z, 1.0);
    EXPECT_EQ(a->description, std::string("demo:") + name + " (n=33)");
    for (int k = 0; k < 33; k += 4)
      for (int j = 0; j < 33; j += 3)
        for (int i = 0; i < 33; ++i)
          ASSERT_FLOAT_EQ(float(a->value(i, j, k)), float(fine->value(2 * i, 2 * j, 2 * k))) << i << "," << j << "," << k;
    EXPECT_GE(fine->value_min(), 0.0);
    EXPECT_LE(fine->value_max(), 1.0);
    EXPECT_GT(fine->value_max(), 0.5);  // not empty
  }
}

TEST(DemoVolumes, MarschnerLobbMatchesTheFormula) {
  auto v = make_demo_volume("demo:marschner-lobb?n=41");
  ASSERT_TRUE(v.ok());
  const double pi = std::numbers::pi;
  auto rho = [&](double x, double y, double z) {
    const double r = std::sqrt(x * x + y * y);
    return (1 - std::sin(pi * z / 2) + 0.25 * (1 + std::cos(2 * pi * 6 * std::cos(pi * r / 2)))) / (2 * 1.25);
  };
  for (int idx : {0, 7, 20, 33, 40}) {
    const int i = idx, j = (idx * 3) % 41, k = 40 - idx;
    const double x = -1 + i * 0.05, y = -1 + j * 0.05, z = -1 + k * 0.05;
    EXPECT_NEAR(v->value(i, j, k), rho(x, y, z), 1e-6) << i << "," << j << "," << k;
  }
  EXPECT_NEAR(v->value(20, 20, 0), 1.0, 1e-6);  // r = 0, z = -1: the maximum
}

TEST(DemoVolumes, ShellAndCloudShape) {
  auto shell = make_demo_volume("demo:shell?n=101");
  ASSERT_TRUE(shell.ok());
  EXPECT_NEAR(shell->value(80, 50, 50), 1.0, 1e-6);  // r = 0.6
  EXPECT_EQ(shell->value(50, 50, 50), 0.0);
  EXPECT_EQ(shell->value(100, 50, 50), 0.0);
  auto cloud = make_demo_volume("demo:cloud");
  ASSERT_TRUE(cloud.ok());
  EXPECT_EQ(cloud->dims(), glm::ivec3(64));
  EXPECT_EQ(cloud->value(0, 30, 30), 0.0);  // fades to zero at the faces
  EXPECT_EQ(cloud->value(63, 63, 63), 0.0);
}

TEST(DemoVolumes, BadSpecsAreRejected) {
  for (const char* spec : {"demo:nothing", "demo:cloud?n=1", "demo:cloud?n=1025", "demo:cloud?n=abc",
                           "demo:cloud?n=", "demo:cloud?size=4", "demo:", "cloud"}) {
    auto v = make_demo_volume(spec);
    ASSERT_FALSE(v.ok()) << spec;
    EXPECT_EQ(v.error().code, ErrorCode::InvalidArgument) << spec;
    EXPECT_NE(v.error().message.find(spec), std::string::npos) << v.error().message;
  }
  EXPECT_NE(make_demo_volume("demo:nothing").error().message.find("marschner-lobb"), std::string::npos);
  EXPECT_TRUE(is_demo_source("demo:shell"));
  EXPECT_FALSE(is_demo_source("shell.vti"));
}

}  // namespace
}  // namespace vkvol
