#include <doctest/doctest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "helpers.hpp"

using namespace raycontact;

TEST_CASE("parallel loops cover every index once, rethrow exceptions and allow nesting") {
  for (std::size_t n : {0u, 1u, 7u, 511u, 513u, 10000u, 100003u}) {
    std::vector<int> hits(n, 0);
    for_each_range(ParallelPolicy(4, 16), n, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) ++hits[i];
    });
    for (int h : hits) REQUIRE(h == 1);
  }
  // Many back-to-back loops on the shared pool (the per-step pattern of a simulation).
  std::atomic<long> sum{0};
  for (int rep = 0; rep < 2000; ++rep)
    for_each_range(ParallelPolicy(3, 8), 100,
                   [&](std::size_t b, std::size_t e) { sum += long(e - b); });
  CHECK(sum == 2000 * 100);
  CHECK_THROWS_AS(for_each_range(ParallelPolicy(4, 16), 1000,
                                 [&](std::size_t b, std::size_t) {
                                   if (b > 500) throw std::runtime_error("chunk failed");
                                 }),
                  std::runtime_error);
  std::atomic<long> inner{0};
  for_each_range(ParallelPolicy(4, 16), 256, [&](std::size_t b, std::size_t e) {
    for_each_range(ParallelPolicy(4, 4), e - b,
                   [&](std::size_t ib, std::size_t ie) { inner += long(ie - ib); });
  });
  CHECK(inner == 256);
}
