#pragma once
#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace vantage {

/// Runs fn(begin, end) over [0, n) split into contiguous chunks on up to `threads` threads.
/// Each index is processed exactly once, so results written per index do not depend on threads.
/// The first exception thrown by a worker is rethrown after all have joined.
template <class Fn>
void parallelFor(std::size_t n, int threads, Fn&& fn) {
  const std::size_t t = std::max<std::size_t>(1, std::min<std::size_t>(threads < 1 ? 1 : threads, n));
  if (t <= 1 || n < 2) {
    if (n) fn(std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(t);
  const std::size_t chunk = (n + t - 1) / t;
  for (std::size_t w = 0; w < t; ++w) {
    const std::size_t b = w * chunk, e = std::min(n, b + chunk);
    if (b >= e) break;
    pool.emplace_back([&, w, b, e] {
      try {
        fn(b, e);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  for (auto& err : errors)
    if (err) std::rethrow_exception(err);
}

int hardwareThreads();

}  // namespace vantage
