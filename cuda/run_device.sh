#!/usr/bin/env bash
# One device call (~5 min): GPU tests, compute-sanitizer memcheck and racecheck, the GPU
# benchmark, the harness (GPU column of Figure 7). From the repository root on the GPU machine,
# with the build folder carried:  bash cuda/run_device.sh BUILD_DIR OUT_DIR [harness args]
set -uo pipefail
B=${1:-build-cuda}
O=${2:-${OUT:-out}}
shift 2 || true
mkdir -p "$O/harness"
{ nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.sm,clocks.max.sm --format=csv; nproc; lscpu | grep "Model name"; } > "$O/tests.txt" 2>&1
echo "== GPU tests"
timeout 100 "$B/cuda/raycontact_cuda_tests" >> "$O/tests.txt" 2>&1; echo "tests exit $?"
grep -E "NVIDIA|test cases|assertions|FAILED|ERROR|MESSAGE|LBVH" "$O/tests.txt" | head -30
echo "== compute-sanitizer"
export RAYCONTACT_CUDA_TEST_SEEDS=1
{ timeout 45 compute-sanitizer --tool memcheck --error-exitcode 3 "$B/cuda/raycontact_cuda_tests" -tc="*random*,*bad input*"; echo "memcheck exit $?";
  timeout 35 compute-sanitizer --tool racecheck --error-exitcode 3 "$B/cuda/raycontact_cuda_tests" -tc="*random*"; echo "racecheck exit $?"; } > "$O/sanitizer.txt" 2>&1
grep -E "exit|ERROR SUMMARY|RACECHECK SUMMARY|test cases" "$O/sanitizer.txt"
unset RAYCONTACT_CUDA_TEST_SEEDS
echo "== GPU benchmark"
timeout 120 "$B/cuda/raycontact_bench_cuda" "$O" > "$O/bench.txt" 2>&1; echo "bench exit $?"
cat "$O/bench.txt"
echo "== harness"
timeout 100 "$B/bench/raycontact-harness" --no-plots --brute-cap 5 --out "$O/harness" "$@" > "$O/harness/log.txt" 2>&1; echo "harness exit $?"
grep -E "converged|GPU|at 2.6" "$O/harness/harness.md" | cut -c1-300
