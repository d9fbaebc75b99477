#pragma once
/// Compiler portability: the one host/device macro, the one force-inline macro, assertions.

#include <cstdio>
#include <cstdlib>

#if defined(__CUDACC__) || defined(__HIPCC__)
#define RAYCONTACT_HD __host__ __device__
#else
#define RAYCONTACT_HD
#endif

#if defined(_MSC_VER)
#define RAYCONTACT_INLINE __forceinline
#else
#define RAYCONTACT_INLINE inline __attribute__((always_inline))
#endif

namespace raycontact::detail {
[[noreturn]] inline void assertion_failed(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "raycontact: internal check failed: %s at %s:%d\n", expr, file, line);
  std::abort();
}
}  // namespace raycontact::detail

#if defined(__CUDA_ARCH__)
#define RAYCONTACT_VERIFY(cond) \
  do {                          \
    if (!(cond)) __trap();      \
  } while (0)
#else
/// Programmer-error check kept in release builds (tier 1 of the error tiers: programmer errors;
/// bad input throws raycontact::Error, CUDA failures become Error at one host boundary).
#define RAYCONTACT_VERIFY(cond)                                                     \
  do {                                                                              \
    if (!(cond)) ::raycontact::detail::assertion_failed(#cond, __FILE__, __LINE__); \
  } while (0)
#endif

#if defined(NDEBUG)
#define RAYCONTACT_ASSERT(cond) ((void)0)
#else
/// Programmer-error check in debug builds only.
#define RAYCONTACT_ASSERT(cond) RAYCONTACT_VERIFY(cond)
#endif
