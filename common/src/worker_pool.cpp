#include "graspbench/common/worker_pool.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace graspbench {
namespace {

class SharedQueue final : public WorkQueue {
 public:
  explicit SharedQueue(std::size_t items) : items_(items) {}
  bool next(std::size_t& item) override {
    if (stopped_.load()) return false;
    item = next_++;
    return item < items_;
  }
  void stop() { stopped_ = true; }

 private:
  const std::size_t items_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stopped_{false};
};

}  // namespace

void runWorkers(int workers, std::size_t items, const std::function<void(int worker, WorkQueue& queue)>& worker) {
  if (workers < 1) throw std::invalid_argument("worker pool: workers: expected >= 1, got " + std::to_string(workers));
  if (items == 0) return;
  const int thread_count = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(workers), items));

  SharedQueue queue(items);
  std::mutex failure_mutex;
  std::exception_ptr failure;
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(thread_count));
  for (int w = 0; w < thread_count; ++w)
    threads.emplace_back([&, w] {
      try {
        worker(w, queue);
      } catch (...) {
        queue.stop();
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    });
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace graspbench
