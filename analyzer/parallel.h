// The one thread pool: independent jobs on worker threads, their results handed on in order.
#pragma once

#include <cstddef>
#include <functional>

namespace graspscore {

// Runs work(i, worker) for every i in [0, n) on min(threads, n) worker threads (worker is the
// thread's index, so that work can keep per-thread state such as an mjData), and done(i) on the
// calling thread in index order, each as soon as work(i) has finished and done has seen every
// earlier index. The first exception thrown by work or done stops the jobs not yet begun and
// is rethrown once every thread has stopped. threads < 1 counts as 1.
void RunInOrder(std::size_t n, int threads, const std::function<void(std::size_t i, int worker)>& work,
                const std::function<void(std::size_t i)>& done);

}  // namespace graspscore
