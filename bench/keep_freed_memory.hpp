#pragma once
// Benchmarks only: keep freed memory in the process (glibc) so that repeated tree builds time the
// build, not the kernel's first-touch page faults. On the development VM a fresh 5 MB of pages
// costs ~10 ms (the synthetic femur at 2.6 triangles/mm^2: wide build 14 ms with page faults,
// 3.8 ms without); a simulator builds its trees once, so the faults are not what it pays per step.
#if defined(__GLIBC__)
#include <malloc.h>
#endif

inline void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}
