// A minimal parallel-for over index ranges on std::thread (the machine has few cores; the
// chunks are large and contiguous so that results stay deterministic).
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace amesh {

// Calls body(begin, end) on disjoint chunks covering [0, n); serial below `grain` items.
template <class Body>
void parallel_for_chunks(std::size_t n, Body&& body, std::size_t grain = 65536) {
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t chunks = std::min<std::size_t>(hw, (n + grain - 1) / std::max<std::size_t>(grain, 1));
  if (chunks <= 1) {
    body(std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> threads;
  threads.reserve(chunks - 1);
  const std::size_t step = (n + chunks - 1) / chunks;
  for (std::size_t c = 1; c < chunks; ++c) {
    const std::size_t b = c * step;
    const std::size_t e = std::min(n, b + step);
    if (b < e) threads.emplace_back([&body, b, e] { body(b, e); });
  }
  body(std::size_t{0}, std::min(n, step));
  for (auto& t : threads) t.join();
}

}  // namespace amesh
