// A minimal parallel-for over index ranges on std::thread. Work is handed out in blocks from an
// atomic counter, so that a thread that runs slower (a busy core, a descheduled virtual CPU)
// simply takes fewer blocks. Every item is computed independently, so results do not depend on
// the schedule. A body that throws stops the hand-out of further blocks; the first exception
// reaches the caller (typed, as thrown) once every thread has finished its current block.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace amesh {

// Calls body(begin, end) on disjoint blocks covering [0, n); serial below 2 * `grain` items.
// `grain` is also the block size, a multiple of 8 keeps the batch kernels' blocks full.
template <class Body>
void parallel_for_chunks(std::size_t n, Body&& body, std::size_t grain = 16384) {
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  grain = std::max<std::size_t>(grain, 1);
  const std::size_t blocks = (n + grain - 1) / grain;
  const std::size_t workers = std::min(hw, blocks / 2);
  if (workers <= 1) {
    body(std::size_t{0}, n);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_guard;
  auto run = [&]() noexcept {
    for (std::size_t block = next.fetch_add(1); block < blocks; block = next.fetch_add(1)) {
      const std::size_t begin = block * grain;
      try {
        body(begin, std::min(n, begin + grain));
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_guard);
        if (!failure) failure = std::current_exception();
        next.store(blocks);  // no further blocks
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(workers - 1);
  try {
    for (std::size_t t = 1; t < workers; ++t) threads.emplace_back(run);
  } catch (...) {  // no thread could be started: the calling thread does all the blocks
  }
  run();
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace amesh
