#pragma once
/// \file worker_pool.hpp
/// The one way graspbench spreads independent items (trials, datagen images) over threads.
///
/// Items go to whichever worker is free next, so the order in which items finish depends on timing; callers
/// that write results keep them keyed by item (or sorted) so that files do not depend on the worker count.

#include <cstddef>
#include <functional>
#include <utility>

namespace graspbench {

/// Hands out item indices to the workers of one runWorkers() call; safe to call from every worker at once.
class WorkQueue {
 public:
  virtual ~WorkQueue() = default;
  /// Stores the next item in `item` and returns true; false when the items are used up or a worker failed.
  virtual bool next(std::size_t& item) = 0;
};

/// Runs worker(w, queue) on min(workers, items) threads of their own (none when items == 0); each worker takes
/// items from the queue until it is empty. The first exception a worker throws is rethrown here after every
/// thread has joined; from then on the queue hands out nothing, so the other workers stop after their current
/// item. Throws std::invalid_argument for workers < 1.
void runWorkers(int workers, std::size_t items, const std::function<void(int worker, WorkQueue& queue)>& worker);

/// runWorkers() with per-thread state: make_state(w) runs on worker w's thread before its first item and the
/// state lives, on that thread, until the worker has no items left (an OpenGL context must be made, used and
/// destroyed on one thread). Then task(state, w, item) runs for each item the worker takes.
template <class MakeState, class Task>
void forEachOnWorkers(int workers, std::size_t items, MakeState&& make_state, Task&& task) {
  runWorkers(workers, items, [&](int worker, WorkQueue& queue) {
    auto state = make_state(worker);
    for (std::size_t item = 0; queue.next(item);) task(state, worker, item);
  });
}

}  // namespace graspbench
