#!/usr/bin/env bash
# Issue 30's device runs, in priority order, each stage under its own time limit, everything
# written under one folder and packed into $OUT/results.tgz after every stage (so a call that runs
# past its limit still brings back what it finished). From the repository root on the device:
#   bash cuda/device_session.sh BUILD first|second
# first:  GPU tests, the 64-variant GPU/CPU study comparison (batches 1, 8, 64, twice), the
#         1,000-variant study in one batch, the GPU benchmark beside
#         BUILD/baseline/raycontact_bench_cuda_v06, then (time allowing, BUDGET s in all)
#         sanitizers, consumer, Python, harness (cuda/run_device.sh with SKIP_TESTS=1).
# second: the 1,000-variant study in one batch and the batch-size curve (the first 256 in batches of
#         256, the first 64 in batches of 16), the host CPU's one-core and all-core baselines.
set -uo pipefail
B=${1:-build-dev}
MODE=${2:-first}
O=/tmp/session_out
mkdir -p "$O" "$OUT"
pack() { tar czf "$OUT/results.tgz" -C "$O" . 2>/dev/null; }
START=$(date +%s)
BUDGET=${BUDGET:-560}  # seconds this call may use; a stage that cannot finish in what is left is skipped
stage() {  # stage NAME SECONDS command...: log with a wall time, then pack
  local name=$1 limit=$2; shift 2
  local left=$(( BUDGET - ($(date +%s) - START) ))
  if [ "$left" -lt 20 ]; then echo "=== $name skipped: $left s left" | tee -a "$O/log.txt"; return; fi
  [ "$limit" -gt "$left" ] && limit=$left
  local s=$(date +%s)
  echo "=== $name (limit $limit s) at $(date -u +%T)" | tee -a "$O/log.txt"
  timeout "$limit" "$@" >> "$O/$name.txt" 2>&1
  local rc=$?
  echo "=== $name exit $rc, $(( $(date +%s) - s )) s" | tee -a "$O/log.txt"
  tail -40 "$O/$name.txt"
  pack
}
{ nvidia-smi; nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.sm,clocks.max.sm --format=csv;
  nproc; lscpu | grep "Model name"; python3 --version; python3 -c "import numpy; print('numpy', numpy.__version__)"; } > "$O/machine.txt" 2>&1
head -30 "$O/machine.txt"
export LD_LIBRARY_PATH="$B/lib:${LD_LIBRARY_PATH:-}"
G="$B/bin/raycontact-gait"
if [ "$MODE" = first ]; then  # the essentials, in order: tests, equality, the 1,000, the benchmark
  export RAYCONTACT_KNEE_DIR="$PWD/data/lenhart2015"
  stage gpu_tests 90 "$B/cuda/raycontact_cuda_tests"
  grep -E "test cases|assertions|FAILED|ERROR|stiffness" "$O/gpu_tests.txt" | head -20
  SKIP_TESTS=1 SKIP_BENCH=1 stage study_compare 200 bash apps/gait/study/run_study_device.sh "$B" "$O/study" compare
  S=/tmp/gpu_study1; rm -rf $S; mkdir -p $S
  "$G" study plan apps/gait/study/gpu1000.toml --out $S/all > /dev/null
  stage thousand 150 "$G" study run $S/all --all --gpu --batch 1000
  "$G" study collect $S/all --no-plots >> "$O/thousand.txt" 2>&1; cp $S/all/table.csv "$O/table_1000.csv" 2>/dev/null; pack
  mkdir -p "$O/bench"
  stage bench 60 "$B/cuda/raycontact_bench_cuda" "$O/bench"
  stage bench_v06 60 "$B/baseline/raycontact_bench_cuda_v06" /tmp
  stage bench_272_pairs 60 bash -c "for r in 1 2; do $B/cuda/raycontact_bench_cuda /tmp 272 | tail -1; $B/baseline/raycontact_bench_cuda_v06 /tmp 272 | tail -1; done"
  SKIP_TESTS=1 SKIP_BENCH=1 stage device_rest 200 bash cuda/run_device.sh "$B" "$O/device"
elif [ "$MODE" = last ]; then  # a short call: the headline numbers first, the CPU comparison after
  export RAYCONTACT_KNEE_DIR="$PWD/data/lenhart2015"
  stage gpu_tests 60 "$B/cuda/raycontact_cuda_tests"
  S=/tmp/gpu_study1; rm -rf $S; mkdir -p $S
  "$G" study plan apps/gait/study/gpu1000.toml --out $S/all > /dev/null
  stage thousand 120 "$G" study run $S/all --all --gpu --batch 1000
  "$G" study collect $S/all --no-plots >> "$O/thousand.txt" 2>&1; cp $S/all/table.csv "$O/table_1000.csv" 2>/dev/null; pack
  stage bench_272_pairs 50 bash -c "for r in 1 2; do $B/cuda/raycontact_bench_cuda /tmp 272 | tail -1; $B/baseline/raycontact_bench_cuda_v06 /tmp 272 | tail -1; done"
  SKIP_TESTS=1 SKIP_BENCH=1 stage study_compare 200 bash apps/gait/study/run_study_device.sh "$B" "$O/study" compare
  mkdir -p "$O/bench"
  stage bench 60 "$B/cuda/raycontact_bench_cuda" "$O/bench"
else
  S=/tmp/gpu_study2
  rm -rf $S; mkdir -p $S
  "$G" study plan apps/gait/study/gpu1000.toml --out $S/all > /dev/null || exit 1
  for d in b1000 b256 b16; do cp -r $S/all $S/$d; done
  stage thousand 200 "$G" study run $S/b1000 --all --gpu --batch 1000
  "$G" study status $S/b1000 | head -3 | tee -a "$O/log.txt"
  "$G" study collect $S/b1000 --no-plots >> "$O/thousand.txt" 2>&1; cp $S/b1000/table.csv "$O/table_1000.csv"; pack
  stage batch256 120 "$G" study run $S/b256 --index 0 --chunk 256 --gpu --batch 256
  stage batch16 120 "$G" study run $S/b16 --index 0 --chunk 64 --gpu --batch 16
  stage cpu_all_cores 120 "$G" study run $S/all --index 0 --chunk 128 --jobs "$(nproc)" --quiet
  "$G" study collect $S/all --no-plots > /dev/null 2>&1; cp $S/all/table.csv "$O/table_cpu128.csv"; pack
  python3 - "$S" <<'PY' > "$O/compare_1000.txt" 2>&1
import csv, sys
S = sys.argv[1]
g = {r["variant"]: r for r in csv.DictReader(open(f"{S}/b1000/table.csv"))}
c = {r["variant"]: r for r in csv.DictReader(open(f"{S}/all/table.csv"))}
print("GPU variants", len(g), "statuses", sorted({r["status"] for r in g.values()}))
w = 0.0; n = 0
for k in c:
    if k not in g: continue
    n += 1
    for col, x in c[k].items():
        if col in ("variant", "status"): continue
        w = max(w, abs(float(g[k][col]) - float(x)) / max(abs(float(x)), 1e-6))
print("first", n, "variants, worst relative difference GPU (batch 1000) to CPU:", w)
PY
  cat "$O/compare_1000.txt"; pack
fi
pack
