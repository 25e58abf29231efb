// Work split over the machine's cores: `parallel_ranges(n, body)` calls body(begin, end) on
// contiguous ranges that cover 0 .. n, each range on its own thread (the calling thread takes the
// first). Each index is handled exactly once, so a body that writes only its own indices' results
// gives the same output whatever the number of threads. An exception thrown by a body is rethrown
// in the caller once every thread has finished (the first range's first).
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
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
  std::vector<std::exception_ptr> failed(threads);
  const std::size_t step = (n + threads - 1) / threads;
  auto run = [&body, &failed](std::size_t t, std::size_t b, std::size_t e) {
    try {
      body(b, e);
    } catch (...) {
      failed[t] = std::current_exception();
    }
  };
  for (std::size_t t = 1; t < threads; ++t) {
    const std::size_t b = std::min(n, t * step), e = std::min(n, b + step);
    workers.emplace_back(run, t, b, e);
  }
  run(0, 0, std::min(n, step));
  for (std::thread& w : workers) w.join();
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
}

}  // namespace autorig
