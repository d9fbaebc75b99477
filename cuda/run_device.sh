#!/usr/bin/env bash
# One device call: GPU tests, compute-sanitizer (memcheck, racecheck), the GPU benchmark.
# Usage on the GPU machine, from the repository root, with the build folder carried:
#   bash cuda/run_device.sh BUILD_DIR OUT_DIR
set -uo pipefail
B=${1:-build-cuda}
O=${2:-${OUT:-out}}
mkdir -p "$O"
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.sm,clocks.max.sm --format=csv | tee "$O/gpu.txt"
echo "== GPU tests"
timeout 300 "$B/cuda/raycontact_cuda_tests" 2>&1 | tee "$O/tests.txt" | tail -8
echo "== compute-sanitizer memcheck (random surfaces + synthetic knee)"
timeout 240 compute-sanitizer --tool memcheck --error-exitcode 3 "$B/cuda/raycontact_cuda_tests" -tc="*random*,*bad input*" > "$O/memcheck.txt" 2>&1
echo "memcheck exit $?"; tail -4 "$O/memcheck.txt"
echo "== compute-sanitizer racecheck"
timeout 240 compute-sanitizer --tool racecheck --error-exitcode 3 "$B/cuda/raycontact_cuda_tests" -tc="*random*" > "$O/racecheck.txt" 2>&1
echo "racecheck exit $?"; tail -4 "$O/racecheck.txt"
if [ "${SKIP_BENCH:-0}" != 1 ]; then
  echo "== GPU benchmark"
  timeout 400 "$B/cuda/raycontact_bench_cuda" "$O" 2>&1 | tee "$O/bench.txt"
fi
