// Engine::render_async: the frame split into chunks gives the image the blocking render gives, bit
// for bit, reports progress by chunk, and a cancel stops it within a chunk, leaving the engine to
// render its next frame correctly.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "test_support.h"
#include "test_volumes.h"

namespace vkvol {
namespace {

using test::GpuTest;

class AsyncRender : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    volume_ = test::smooth_blobs(32);
    ASSERT_TRUE(engine().set_volume(volume_).ok());
    settings_.width = settings_.height = 48;
    settings_.slices = 64;
    camera_ = Camera::fit(volume_.bounds(), {0.3, -0.4, -1.0}, Projection::Perspective, 1.0);
    light_ = camera_key_light();
  }
  Image render_blocking() {
    auto image = engine().render(tf_, camera_, {&light_, 1}, settings_);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(1, 1);
  }
  Volume volume_;
  TransferFunction tf_ = test::ramp_tf(0.6, 0.1);
  RenderSettings settings_;
  Camera camera_;
  Light light_;
};

TEST_F(AsyncRender, ChunkedFramesEqualTheBlockingRenderAndReportEachChunk) {
  for (Technique t : all_techniques()) {
    settings_.technique = t;
    for (bool terminate : {false, true}) {
      settings_.termination_opacity = terminate ? 0.9 : 1.0;  // both eye-pass orders of view-aligned
      const Image blocking = render_blocking();
      std::vector<double> reported;
      std::mutex m;
      AsyncRenderOptions options;
      options.chunks = 8;
      options.on_progress = [&](double p) {
        std::lock_guard lock(m);
        reported.push_back(p);
      };
      auto task = engine().render_async(tf_, camera_, {&light_, 1}, settings_, options);
      ASSERT_TRUE(task.ok()) << task.error().message;
      auto image = task->wait();
      ASSERT_TRUE(image.ok()) << image.error().message;
      EXPECT_EQ(compare_images(*image, blocking).rmse, 0.0) << to_string(t) << (terminate ? ", terminating" : "");
      EXPECT_EQ(task->progress(), 1.0);
      ASSERT_FALSE(reported.empty());
      EXPECT_EQ(reported.back(), 1.0);
      for (std::size_t i = 1; i < reported.size(); ++i) EXPECT_GT(reported[i], reported[i - 1]);
      // Axis-aligned frames are one draw, so one chunk; the sliced techniques split as asked.
      const std::size_t expected = t == Technique::AxisAligned ? 1 : 8;
      EXPECT_EQ(reported.size(), expected) << to_string(t) << (terminate ? ", terminating" : "");
      EXPECT_FALSE(task->wait().ok()) << "the result is taken once";
    }
  }
}

// Cancelled at 10 % of a large frame: it stops within the chunk in flight, and the engine's next
// frame is the one it would have rendered anyway.
TEST_F(AsyncRender, CancelAtTenPercentStopsWithinAChunkAndTheNextFrameIsRight) {
  settings_.technique = Technique::HalfAngle;
  settings_.width = settings_.height = 256;
  settings_.slices = 1024;
  const Image expected = render_blocking();

  constexpr int kChunks = 32;
  AsyncRenderOptions options;
  options.chunks = kChunks;
  std::atomic<int> chunks_seen{0};
  options.on_progress = [&](double) { ++chunks_seen; };
  auto started = engine().render_async(tf_, camera_, {&light_, 1}, settings_, options);
  ASSERT_TRUE(started.ok()) << started.error().message;
  RenderTask task = std::move(started).value();
  while (task.progress() < 0.1 && !task.done()) std::this_thread::sleep_for(std::chrono::microseconds(200));
  // Chunks finished when cancelled, from progress (published before on_progress runs, so a count
  // of on_progress calls read here could lag it by one).
  const int at_cancel = int(std::lround(task.progress() * kChunks));
  const auto cancel_time = std::chrono::steady_clock::now();
  task.cancel();
  const auto result = task.wait();
  const double stop_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - cancel_time).count();
  ASSERT_FALSE(result.ok()) << "cancelled at " << at_cancel << " of " << kChunks << " chunks";
  EXPECT_EQ(result.error().code, ErrorCode::Cancelled) << result.error().message;
  const int after_cancel = chunks_seen.load() - at_cancel;
  std::printf("cancelled after %d of %d chunks; %d more finished after cancel(), wait() returned in %.1f ms\n",
              at_cancel, kChunks, after_cancel, stop_ms);
  EXPECT_LE(after_cancel, 1) << "at most the chunk in flight finishes";
  EXPECT_LT(task.progress(), 0.25);

  EXPECT_EQ(compare_images(render_blocking(), expected).rmse, 0.0) << "the next frame after a cancel";
}

TEST_F(AsyncRender, ErrorsComeBackThroughWait) {
  Camera bad = camera_;
  bad.up = glm::dvec3(0.0);
  auto task = engine().render_async(tf_, bad, {&light_, 1}, settings_);
  ASSERT_TRUE(task.ok());
  const auto r = task->wait();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("up"), std::string::npos) << r.error().message;
  AsyncRenderOptions options;
  options.chunks = 0;
  EXPECT_FALSE(engine().render_async(tf_, camera_, {&light_, 1}, settings_, options).ok());
  RenderTask empty;
  EXPECT_FALSE(empty.wait().ok());
  // A task dropped unfinished cancels and joins; the engine carries on.
  { auto dropped = engine().render_async(tf_, camera_, {&light_, 1}, settings_); }
  EXPECT_EQ(compare_images(render_blocking(), render_blocking()).rmse, 0.0);
}

}  // namespace
}  // namespace vkvol
