// The references' thread pool: image rows handed out one at a time to `threads` workers (this
// thread among them). Each pixel depends on nothing but its coordinates, so the result is the
// same for any thread count.
#pragma once

#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace vkvol::reference {

template <class Row>
void for_each_row(int threads, int height, const std::function<void(int, int)>& on_progress, Row row) {
  std::atomic<int> next_row{0};
  std::mutex progress_mutex;
  int rows_done = 0;
  auto work = [&] {
    for (int y = next_row++; y < height; y = next_row++) {
      row(y);
      if (on_progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        on_progress(++rows_done, height);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) {
    try {
      pool.emplace_back(work);
    } catch (const std::exception&) {
      break;  // no more threads: the ones started and this one finish the rows
    }
  }
  work();
  for (std::thread& t : pool) t.join();
}

}  // namespace vkvol::reference
