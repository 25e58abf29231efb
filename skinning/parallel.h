// Work split over the machine's cores: `parallel_ranges(n, body)` calls body(begin, end) on
// contiguous ranges that cover 0 .. n, each range on its own thread (the calling thread takes the
// first). Each index is handled exactly once, so a body that writes only its own indices' results
// gives the same output whatever the number of threads.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace autorig {

template <class Body>
void parallel_ranges(std::size_t n, Body&& body, std::size_t min_per_thread = 256) {
  const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads =
      std::clamp<std::size_t>(n / std::max<std::size_t>(1, min_per_thread), 1, cores);
  if (threads <= 1) {
    body(std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> workers;
  const std::size_t step = (n + threads - 1) / threads;
  for (std::size_t t = 1; t < threads; ++t) {
    const std::size_t b = std::min(n, t * step), e = std::min(n, b + step);
    workers.emplace_back([&body, b, e] { body(b, e); });
  }
  body(std::size_t{0}, std::min(n, step));
  for (std::thread& w : workers) w.join();
}

}  // namespace autorig
