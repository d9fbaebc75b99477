#pragma once
#include <algorithm>
#include <cstddef>
#include <thread>

#include "thread_pool.hpp"

namespace raycontact {

/// CRTP base of every execution policy (dispatch by overload, like Thrust's execution_policy_base).
template <class Derived>
struct ExecutionPolicy {
  [[nodiscard]] const Derived& derived() const { return static_cast<const Derived&>(*this); }
};

/// Sequential execution on the calling thread.
struct SequentialPolicy : ExecutionPolicy<SequentialPolicy> {};

/// Parallel execution on a process-wide pool of std::threads (execution/thread_pool.hpp).
/// std::thread rather than OpenMP keeps the header-only library free of a runtime that every
/// consumer would have to link; fixed chunk boundaries keep results identical to `seq` (no
/// per-thread reductions: see contact/evaluate.hpp).
struct ParallelPolicy : ExecutionPolicy<ParallelPolicy> {
  constexpr ParallelPolicy() = default;
  constexpr explicit ParallelPolicy(unsigned thread_count_, std::size_t grain_ = 512)
      : threads(thread_count_), grain(grain_) {}
  /// Threads to use, the caller included; 0 = std::thread::hardware_concurrency().
  unsigned threads = 0;
  /// Minimum items per chunk: shorter loops run on the calling thread.
  std::size_t grain = 512;

  [[nodiscard]] unsigned thread_count() const {
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    return threads == 0 ? hw : threads;
  }
};

inline constexpr SequentialPolicy seq{};
inline constexpr ParallelPolicy par{};

/// Calls body(begin, end) over [0, n) in one range.
template <class Body>
void for_each_range(const SequentialPolicy&, std::size_t n, Body&& body) {
  if (n > 0) body(std::size_t(0), n);
}

/// Calls body(begin, end) over [0, n) in contiguous chunks of at least `grain` items, a few per
/// thread for balance, on the pool. The body must only write to per-index outputs. An exception
/// in any chunk is rethrown on the caller.
template <class Body>
void for_each_range(const ParallelPolicy& policy, std::size_t n, Body&& body) {
  const std::size_t threads = policy.thread_count();
  const std::size_t grain = std::max<std::size_t>(policy.grain, 1);
  const std::size_t chunks = std::min((n + grain - 1) / grain, 4 * threads);
  if (threads <= 1 || chunks <= 1) {
    if (n > 0) body(std::size_t(0), n);
    return;
  }
  const std::size_t size = (n + chunks - 1) / chunks;
  detail::ThreadPool::instance().run(chunks, unsigned(threads), [&](std::size_t c) {
    const std::size_t b = c * size, e = std::min(n, b + size);
    if (b < e) body(b, e);
  });
}

}  // namespace raycontact
