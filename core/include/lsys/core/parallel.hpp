// The one fork-join of lsys, over numbered tasks. The first exception in task order is
// rethrown on the calling thread once every task has run, so the error a user sees does not
// depend on the thread count; nothing calls std::terminate.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace lsys::core {

template <typename F>
void parallel_for(unsigned threads, std::size_t n, F&& f) {
  if (threads <= 1 || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(n);
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        f(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (unsigned t = 1; t < threads && t < n; ++t) pool.emplace_back(work);
    work();
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

// Calls f(begin, end) on `threads` contiguous chunks of [0, n) (fewer for a small n: one per
// kChunkMin items), each on its own thread; errors as parallel_for's.
template <typename F>
void parallel_chunks(std::size_t n, unsigned threads, F&& f) {
  constexpr std::size_t kChunkMin = 1024;  // below this a thread costs more than it saves
  threads = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(n / kChunkMin + 1)));
  parallel_for(threads, threads, [&](std::size_t t) { f(n * t / threads, n * (t + 1) / threads); });
}

}  // namespace lsys::core
