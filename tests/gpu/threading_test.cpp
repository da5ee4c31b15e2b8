// What engine.h and volume.h state about threads: separate engines render concurrently, one
// engine shared by two threads serialises their calls (each gets exactly its own frame), and a
// Volume's lazily computed range and histogram may be asked for from several threads at once.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <thread>
#include <vector>

#include "test_support.h"
#include "test_volumes.h"

namespace vkvol {
namespace {

using test::GpuTest;

struct Job {
  Volume volume;
  TransferFunction tf;
  Camera camera;
  RenderSettings settings;
  Light light;
};

Job job(int n, Technique technique, glm::dvec3 view) {
  Job j{test::smooth_blobs(n), test::ramp_tf(0.5, 0.1), {}, {}, camera_key_light()};
  j.settings.width = j.settings.height = 32;
  j.settings.slices = 32;
  j.settings.technique = technique;
  j.camera = Camera::fit(j.volume.bounds(), view, Projection::Perspective, 1.0);
  return j;
}

Image render(Engine& engine, const Job& j) {
  auto image = engine.render(j.tf, j.camera, {&j.light, 1}, j.settings);
  EXPECT_TRUE(image.ok()) << image.error().message;
  return image.ok() ? std::move(image).value() : Image(1, 1);
}

class Threading : public GpuTest {};

TEST_F(Threading, TwoEnginesOnTwoThreadsRenderWhatEachRendersAlone) {
  const Job jobs[2] = {job(20, Technique::HalfAngle, {0.2, -0.3, -1.0}), job(24, Technique::ViewAligned, {1.0, 0.2, 0.3})};
  Image alone[2];
  for (int t = 0; t < 2; ++t) {
    ASSERT_TRUE(engine().set_volume(jobs[t].volume).ok());
    alone[t] = render(engine(), jobs[t]);
  }
  EngineOptions options;
  options.validate = true;
  std::atomic<int> messages{0};
  options.on_validation_message = [&](const std::string&) { ++messages; };
  std::vector<Engine> engines;
  for (int t = 0; t < 2; ++t) {
    auto created = Engine::create(options);
    ASSERT_TRUE(created.ok()) << created.error().message;
    engines.push_back(std::move(created).value());
  }
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      if (!engines[std::size_t(t)].set_volume(jobs[t].volume).ok()) ++mismatches;
      for (int frame = 0; frame < 8; ++frame) {
        Job varied = jobs[t];
        varied.settings.slices = 32 + frame;  // no replay: every frame is recorded afresh
        auto image = engines[std::size_t(t)].render(varied.tf, varied.camera, {&varied.light, 1}, varied.settings);
        if (!image.ok()) ++mismatches;
      }
      auto last = engines[std::size_t(t)].render(jobs[t].tf, jobs[t].camera, {&jobs[t].light, 1}, jobs[t].settings);
      if (!last.ok() || compare_images(*last, alone[t]).rmse != 0.0) ++mismatches;
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches.load(), 0);
  EXPECT_EQ(messages.load(), 0) << "validation messages from the two engines";
}

TEST_F(Threading, OneEngineSharedByTwoThreadsSerialisesTheirFrames) {
  Job jobs[2] = {job(20, Technique::HalfAngle, {0.2, -0.3, -1.0}), job(20, Technique::Translucent, {-0.8, 0.1, -0.5})};
  ASSERT_TRUE(engine().set_volume(jobs[0].volume).ok());
  Image alone[2] = {render(engine(), jobs[0]), render(engine(), jobs[1])};
  ASSERT_GT(compare_images(alone[0], alone[1]).rmse, 0.0) << "the two threads' frames differ";
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      for (int frame = 0; frame < 10; ++frame) {
        auto image = engine().render(jobs[t].tf, jobs[t].camera, {&jobs[t].light, 1}, jobs[t].settings);
        if (!image.ok() || compare_images(*image, alone[t]).rmse != 0.0) ++mismatches;
        auto plan = engine().plan(jobs[t].tf, jobs[t].camera, {&jobs[t].light, 1}, jobs[t].settings);
        if (!plan.ok()) ++mismatches;
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches.load(), 0) << "a frame rendered another thread's inputs, or failed";
}

TEST(VolumeThreading, ConstMethodsFromManyThreadsAgree) {
  for (int round = 0; round < 4; ++round) {
    const Volume fresh = test::smooth_blobs(32);  // its range computed up front
    // The same voxels written through data(): nothing is computed until a thread asks.
    Volume lazy = Volume::create(fresh.dims(), fresh.type(), fresh.spacing(), fresh.origin()).value();
    std::memcpy(lazy.data(), fresh.data(), fresh.size_bytes());
    const Volume& v = lazy;
    std::vector<double> mins(4), maxs(4);
    std::vector<std::size_t> totals(4);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&, t] {
        mins[std::size_t(t)] = v.value_min();
        maxs[std::size_t(t)] = v.value_max();
        totals[std::size_t(t)] = std::size_t(v.histogram().total());
      });
    for (auto& th : threads) th.join();
    for (int t = 0; t < 4; ++t) {
      EXPECT_EQ(mins[std::size_t(t)], fresh.value_min());
      EXPECT_EQ(maxs[std::size_t(t)], fresh.value_max());
      EXPECT_EQ(totals[std::size_t(t)], v.voxel_count());
    }
  }
}

}  // namespace
}  // namespace vkvol
