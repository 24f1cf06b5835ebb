// A deterministic parallel loop: the range is cut into fixed chunks by index, so which thread
// runs a chunk never changes what is computed (each index writes only its own output).
#pragma once

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace ropenet {

/// Number of worker threads for a request of `threads` (0 = hardware concurrency).
inline int resolve_threads(int threads) {
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

/// Calls body(begin, end) over [0, n) in contiguous chunks on up to `threads` threads.
/// The first exception thrown by a chunk is rethrown after all threads have joined.
template <class Body>
void parallel_for(int n, int threads, Body&& body) {
  const int workers = std::max(1, std::min(resolve_threads(threads), n / 64 + 1));
  if (workers == 1) {
    body(0, n);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(workers);
  for (int w = 0; w < workers; ++w) {
    const int begin = static_cast<int>(static_cast<long long>(n) * w / workers);
    const int end = static_cast<int>(static_cast<long long>(n) * (w + 1) / workers);
    pool.emplace_back([&, w, begin, end] {
      try {
        body(begin, end);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  }
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace ropenet
