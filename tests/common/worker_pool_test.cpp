// The worker pool: every item runs exactly once, a worker keeps its thread, per-thread state lives on that
// thread, and the first failure stops the hand-out of new items and reaches the caller.
#include "graspbench/common/worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace graspbench {
namespace {

TEST(WorkerPool, EveryItemRunsExactlyOnce) {
  constexpr std::size_t kItems = 1000;
  std::vector<std::atomic<int>> runs(kItems);
  forEachOnWorkers(
      4, kItems, [](int) { return 0; }, [&](int&, int, std::size_t item) { runs[item]++; });
  for (std::size_t i = 0; i < kItems; ++i) ASSERT_EQ(runs[i].load(), 1) << "item " << i;
}

TEST(WorkerPool, EachWorkerStaysOnOneThreadAndItsStateIsMadeThere) {
  std::mutex m;
  std::map<int, std::set<std::thread::id>> threads_of_worker;
  std::map<int, std::thread::id> state_thread;
  forEachOnWorkers(
      3, 300,
      [&](int w) {
        std::lock_guard<std::mutex> lock(m);
        state_thread[w] = std::this_thread::get_id();
        return w;
      },
      [&](int& state, int w, std::size_t) {
        EXPECT_EQ(state, w);
        std::lock_guard<std::mutex> lock(m);
        threads_of_worker[w].insert(std::this_thread::get_id());
      });
  ASSERT_LE(threads_of_worker.size(), 3u);
  for (const auto& [w, ids] : threads_of_worker) {
    EXPECT_GE(w, 0);
    EXPECT_LT(w, 3);
    ASSERT_EQ(ids.size(), 1u) << "worker " << w;
    EXPECT_EQ(*ids.begin(), state_thread.at(w));
    EXPECT_NE(*ids.begin(), std::this_thread::get_id()) << "workers run on threads of their own";
  }
}

TEST(WorkerPool, NeverMoreWorkersThanItems) {
  std::atomic<int> states{0};
  forEachOnWorkers(
      8, 2, [&](int) { return ++states; }, [](int&, int w, std::size_t) { EXPECT_LT(w, 2); });
  EXPECT_EQ(states.load(), 2);
}

TEST(WorkerPool, NoItemsStartsNoWorker) {
  std::atomic<int> states{0};
  forEachOnWorkers(
      4, 0, [&](int) { return ++states; }, [](int&, int, std::size_t) { FAIL(); });
  EXPECT_EQ(states.load(), 0);
}

TEST(WorkerPool, RejectsFewerThanOneWorker) {
  try {
    runWorkers(0, 5, [](int, WorkQueue&) {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("got 0"), std::string::npos) << e.what();
  }
}

TEST(WorkerPool, FirstFailureReachesTheCallerAndStopsNewItems) {
  constexpr std::size_t kItems = 10000;
  std::atomic<std::size_t> started{0};
  try {
    forEachOnWorkers(
        2, kItems, [](int) { return 0; },
        [&](int&, int, std::size_t item) {
          started++;
          if (item == 3) throw std::runtime_error("item 3 failed");
          std::this_thread::sleep_for(std::chrono::microseconds(200));
        });
    FAIL() << "expected the task's exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 3 failed");
  }
  // Items 0..3 at least; after the failure the other worker finishes its current item. Without the stop all
  // 10000 would run (1 s of sleeps per worker); the bound leaves room for a thread descheduled by a busy machine.
  EXPECT_GE(started.load(), 4u);
  EXPECT_LT(started.load(), 2000u);
}

}  // namespace
}  // namespace graspbench
