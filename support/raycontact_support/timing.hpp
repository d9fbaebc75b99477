#pragma once
// Wall-clock timing of repeated runs for the benchmarks (bench/, cuda/bench/) and the harness:
// the one definition of "median of repeated timings" they report.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <functional>
#include <vector>

namespace raycontact::support {

/// Repeated timings of one piece of work (ms).
struct Timing {
  double median = 0, min = 0, max = 0;
};

/// Times f() at least `min_reps` times and until `min_total_ms` is spent (at most `max_reps`
/// runs), after `warmup` untimed runs.
inline Timing time_runs(const std::function<void()>& f, int min_reps, double min_total_ms = 0,
                        std::size_t max_reps = 1000, int warmup = 0) {
  using Clock = std::chrono::steady_clock;
  auto ms_since = [](Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  };
  for (int i = 0; i < warmup; ++i) f();
  std::vector<double> t;
  const auto start = Clock::now();
  while (int(t.size()) < min_reps || (ms_since(start) < min_total_ms && t.size() < max_reps)) {
    const auto t0 = Clock::now();
    f();
    t.push_back(ms_since(t0));
  }
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], t.front(), t.back()};
}

}  // namespace raycontact::support
