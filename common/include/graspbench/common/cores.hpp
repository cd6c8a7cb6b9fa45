#pragma once
/// \file cores.hpp
/// How many threads "all cores" means, decided in one place for every --threads and --jobs default.

namespace graspbench {

/// The CPUs this process may run on: a Slurm task's or a container's share when its affinity is set (where
/// std::thread::hardware_concurrency() would count the whole node and oversubscribe it), at least 1.
int usableCores();

/// `threads` when it is positive, else usableCores(): the meaning of 0 (the default) in every threads option.
inline int threadsOrAllCores(int threads) { return threads > 0 ? threads : usableCores(); }

}  // namespace graspbench
