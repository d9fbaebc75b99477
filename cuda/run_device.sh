#!/usr/bin/env bash
# One device call (~5 min): GPU tests, compute-sanitizer memcheck and racecheck, the installed
# CUDA component from an out-of-tree consumer, the GPU benchmark, the harness (GPU column of
# Figure 7). From the repository root on the GPU machine, with the build folder carried:
#   bash cuda/run_device.sh BUILD_DIR OUT_DIR [harness args]
# (BUILD_DIR/consumer/consumer_cuda is run when present.) The knee is the repository's data/lenhart2015.
set -uo pipefail
B=${1:-build-cuda}
O=${2:-${OUT:-out}}
shift 2 || true
export RAYCONTACT_KNEE_DIR="$PWD/data/lenhart2015"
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
if [ -x "$B/consumer/consumer_cuda" ]; then
  echo "== out-of-tree consumer of the installed raycontact::cuda"
  "$B/consumer/consumer_cuda"; echo "consumer_cuda exit $?"
fi
echo "== GPU benchmark"
timeout 120 "$B/cuda/raycontact_bench_cuda" "$O" > "$O/bench.txt" 2>&1; echo "bench exit $?"
cat "$O/bench.txt"
echo "== harness"
timeout 100 "$B/bench/raycontact-harness" --no-plots --brute-cap 5 --out "$O/harness" "$@" > "$O/harness/log.txt" 2>&1; echo "harness exit $?"
grep -E "converged|GPU|at 2.6" "$O/harness/harness.md" | cut -c1-300
