// Items 0..n-1 over the machine's cores, interleaved; the first exception a worker throws is
// rethrown in the caller after every worker has stopped.
#pragma once

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace brdfkit::render::detail {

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

}  // namespace brdfkit::render::detail
