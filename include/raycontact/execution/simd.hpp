#pragma once
/// Which SIMD code path the packet queries run (query/nearest_hit_packet.hpp): chosen at run time
/// from what the CPU has, so the library needs no -march flag. SSE2 is the x86-64 baseline; AVX2
/// and AVX-512 (F, VL, BW, DQ) code paths are compiled with target attributes beside it. Every path
/// returns the same hits (the float pre-tests are conservative, the exact tests run in T outside
/// the SIMD code), so the choice changes speed only.
///
/// Override: the environment variable RAYCONTACT_SIMD (`sse2`, `avx2`, `avx512`, `auto`), read
/// once, or set_simd_path(); asking for a path the CPU lacks, or an unknown name, throws.

#include <atomic>
#include <cstdlib>
#include <string>

#include "../core/error.hpp"

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(__CUDACC__) && !defined(RAYCONTACT_NO_SIMD)
#define RAYCONTACT_SIMD_DISPATCH 1
#endif

namespace raycontact {

/// A SIMD code path, in increasing order of width. `generic` is the build's baseline (SSE2 on
/// x86-64, plain C++ elsewhere).
enum class SimdPath { generic = 0, avx2 = 1, avx512 = 2 };

[[nodiscard]] inline const char* simd_path_name(SimdPath p) {
  switch (p) {
    case SimdPath::avx2:
      return "avx2";
    case SimdPath::avx512:
      return "avx512";
    default:
#if defined(RAYCONTACT_SIMD_DISPATCH)
      return "sse2";
#else
      return "generic";
#endif
  }
}

/// The widest path this CPU runs.
[[nodiscard]] inline SimdPath detected_simd_path() {
#if defined(RAYCONTACT_SIMD_DISPATCH)
  static const SimdPath detected = [] {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
        __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq"))
      return SimdPath::avx512;
    if (__builtin_cpu_supports("avx2")) return SimdPath::avx2;
    return SimdPath::generic;
  }();
  return detected;
#else
  return SimdPath::generic;
#endif
}

namespace detail {
/// Throws unless this CPU runs path p.
inline void require_simd_path(SimdPath p) {
  if (int(p) > int(detected_simd_path()))
    throw Error(std::string("SIMD path ") + simd_path_name(p) + " asked for, but this CPU runs " +
                simd_path_name(detected_simd_path()) + " at most");
}
}  // namespace detail

/// Parses a path name (`sse2` or `generic`, `avx2`, `avx512`, `auto` = detected); throws on an
/// unknown name or a path this CPU lacks.
[[nodiscard]] inline SimdPath parse_simd_path(const std::string& name) {
  SimdPath p;
  if (name == "auto" || name.empty())
    return detected_simd_path();
  else if (name == "sse2" || name == "generic")
    p = SimdPath::generic;
  else if (name == "avx2")
    p = SimdPath::avx2;
  else if (name == "avx512")
    p = SimdPath::avx512;
  else
    throw Error("unknown SIMD path '" + name + "' (use sse2, avx2, avx512 or auto)");
  detail::require_simd_path(p);
  return p;
}

namespace detail {
inline std::atomic<int>& simd_path_state() {
  static std::atomic<int> state{-1};  // -1: not chosen yet
  return state;
}
}  // namespace detail

/// Makes every later packet query use path `p` (process-wide); throws if the CPU lacks it.
inline void set_simd_path(SimdPath p) {
  detail::require_simd_path(p);
  detail::simd_path_state().store(int(p), std::memory_order_relaxed);
}

/// The path packet queries use now: set_simd_path's, else RAYCONTACT_SIMD's (read once), else the
/// detected one.
[[nodiscard]] inline SimdPath simd_path() {
  const int s = detail::simd_path_state().load(std::memory_order_relaxed);
  if (s >= 0) return SimdPath(s);
  const char* env = std::getenv("RAYCONTACT_SIMD");
  SimdPath p;
  try {
    p = parse_simd_path(env ? env : "auto");
  } catch (const Error& e) {  // the variable named, so a script sees where the bad name came from
    throw Error(std::string("environment variable RAYCONTACT_SIMD: ") + e.what());
  }
  int expected = -1;
  detail::simd_path_state().compare_exchange_strong(expected, int(p));
  return SimdPath(detail::simd_path_state().load(std::memory_order_relaxed));
}

}  // namespace raycontact
