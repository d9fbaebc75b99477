// The main of the Google Benchmark executables: builds are timed on a warm heap.
#include <benchmark/benchmark.h>

#include "keep_freed_memory.hpp"

int main(int argc, char** argv) {
  keep_freed_memory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
