// Work spread over threads: parallel_for (items interleaved over the cores) and parallel_ranges
// (contiguous ranges, one per part). In both, the first exception a worker throws is rethrown in
// the caller after every worker has stopped.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace brdfkit::core {

template <class F>
void parallel_for(int n, F&& f) {
  const int threads =
      std::max(1, std::min(n, static_cast<int>(std::thread::hardware_concurrency())));
  std::exception_ptr error;
  std::mutex m;
  auto work = [&](int k) {
    try {
      for (int i = k; i < n; i += threads) f(i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(m);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  try {
    for (int k = 1; k < threads; ++k) pool.emplace_back(work, k);
  } catch (...) {  // no more threads: this one does the rest of the work
    for (auto& t : pool) t.join();
    pool.clear();
    for (int k = 0; k < threads; ++k) work(k);
    if (error) std::rethrow_exception(error);
    return;
  }
  work(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

/// fn(begin, end, part) over `parts` contiguous ranges of [0, n), one thread each (the caller's
/// thread takes part 0). Parts are capped so that each has at least `min_per_part` items.
template <class F>
void parallel_ranges(std::size_t n, int parts, F&& fn, std::size_t min_per_part = 4096) {
  parts = std::max(1, std::min<int>(parts, static_cast<int>(n / min_per_part) + 1));
  std::exception_ptr error;
  std::mutex m;
  auto work = [&](int p) {
    try {
      fn(n * static_cast<std::size_t>(p) / static_cast<std::size_t>(parts),
         n * static_cast<std::size_t>(p + 1) / static_cast<std::size_t>(parts), p);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(m);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  int started = 1;
  try {
    for (; started < parts; ++started) pool.emplace_back(work, started);
  } catch (...) {  // no more threads: this one does the parts that did not start
  }
  work(0);
  for (int p = started; p < parts; ++p) work(p);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace brdfkit::core
