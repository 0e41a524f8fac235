#include "analyzer/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace graspscore {

void RunInOrder(std::size_t n, int threads, const std::function<void(std::size_t i, int worker)>& work,
                const std::function<void(std::size_t i)>& done) {
  std::vector<char> ready(n, 0);
  std::mutex mutex;
  std::condition_variable cv;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  const auto fail = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    if (!error) error = std::current_exception();
    stop = true;
    cv.notify_all();
  };
  const auto worker = [&](int w) {
    try {
      for (std::size_t i = next++; i < n && !stop; i = next++) {
        work(i, w);
        std::lock_guard<std::mutex> lock(mutex);
        ready[i] = 1;
        cv.notify_all();
      }
    } catch (...) {
      fail();
    }
  };
  const int count = static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), n)));
  std::vector<std::thread> pool;
  for (int w = 0; w < count; ++w) pool.emplace_back(worker, w);
  for (std::size_t i = 0; i < n; ++i) {
    {
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait(lock, [&] { return ready[i] || stop.load(); });
      if (!ready[i]) break;
    }
    try {
      done(i);
    } catch (...) {
      fail();
      break;
    }
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace graspscore
