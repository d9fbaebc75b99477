#pragma once
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace raycontact {

/// CRTP base of every execution policy (dispatch by overload, like Thrust's execution_policy_base).
template <class Derived>
struct ExecutionPolicy {
  [[nodiscard]] const Derived& derived() const { return static_cast<const Derived&>(*this); }
};

/// Sequential execution on the calling thread.
struct SequentialPolicy : ExecutionPolicy<SequentialPolicy> {};

/// Parallel execution on std::threads started per call. std::thread rather than OpenMP keeps the
/// header-only library free of a runtime that every consumer would have to link, and static
/// chunking keeps results identical to `seq` (no per-thread reductions: see contact/evaluate.hpp).
struct ParallelPolicy : ExecutionPolicy<ParallelPolicy> {
  constexpr ParallelPolicy() = default;
  constexpr explicit ParallelPolicy(unsigned thread_count_, std::size_t grain_ = 2048) : threads(thread_count_), grain(grain_) {}
  /// Threads to use; 0 = std::thread::hardware_concurrency().
  unsigned threads = 0;
  /// Ranges shorter than this run on the calling thread (thread start-up costs ~20 us).
  std::size_t grain = 2048;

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

/// Calls body(begin, end) over [0, n) split into one contiguous chunk per thread. The body must
/// only write to per-index outputs. An exception in any chunk is rethrown on the caller.
template <class Body>
void for_each_range(const ParallelPolicy& policy, std::size_t n, Body&& body) {
  const std::size_t threads = std::min<std::size_t>(policy.thread_count(), (n + policy.grain - 1) / std::max<std::size_t>(policy.grain, 1));
  if (threads <= 1) {
    if (n > 0) body(std::size_t(0), n);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(threads);
  const std::size_t chunk = (n + threads - 1) / threads;
  for (std::size_t t = 1; t < threads; ++t) {
    const std::size_t b = t * chunk, e = std::min(n, b + chunk);
    pool.emplace_back([&, t, b, e] {
      try {
        if (b < e) body(b, e);
      } catch (...) {
        errors[t] = std::current_exception();
      }
    });
  }
  try {
    body(std::size_t(0), std::min(n, chunk));
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace raycontact
