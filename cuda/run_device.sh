#!/usr/bin/env bash
# One device call (~5 min): GPU tests, compute-sanitizer memcheck and racecheck, the installed
# CUDA component from an out-of-tree consumer, the GPU benchmark, the harness (GPU column of
# Figure 7). From the repository root on the GPU machine, with the build folder carried:
#   bash cuda/run_device.sh BUILD_DIR OUT_DIR [harness args]
# (BUILD_DIR/consumer/consumer_cuda is run when present; BASELINE_BENCH=an older
# raycontact_bench_cuda is timed beside ours; SKIP_TESTS=1 / SKIP_BENCH=1 leave the tests / our benchmark out.) The knee is the repository's data/lenhart2015.
set -uo pipefail
B=${1:-build-cuda}
O=${2:-${OUT:-out}}
shift 2 || true
export RAYCONTACT_KNEE_DIR="$PWD/data/lenhart2015"
mkdir -p "$O/harness"
{ nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.sm,clocks.max.sm --format=csv; nproc; lscpu | grep "Model name"; } > "$O/tests.txt" 2>&1
if [ -z "${SKIP_TESTS:-}" ]; then  # SKIP_TESTS=1: the caller ran them in this call
  echo "== GPU tests"
  timeout 100 "$B/cuda/raycontact_cuda_tests" >> "$O/tests.txt" 2>&1; echo "tests exit $?"
  grep -E "NVIDIA|test cases|assertions|FAILED|ERROR|MESSAGE|LBVH" "$O/tests.txt" | head -30
fi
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
if [ -z "${SKIP_BENCH:-}" ]; then  # SKIP_BENCH=1: the caller timed it in this call
echo "== GPU benchmark"
timeout 120 "$B/cuda/raycontact_bench_cuda" "$O" > "$O/bench.txt" 2>&1; echo "bench exit $?"
cat "$O/bench.txt"
fi
if [ -n "${BASELINE_BENCH:-}" ]; then  # an older raycontact_bench_cuda, timed in the same call
  mkdir -p "$O/baseline"
  echo "== baseline GPU benchmark ($BASELINE_BENCH), then both again at the finest density"
  timeout 120 "$BASELINE_BENCH" "$O/baseline" > "$O/bench_baseline.txt" 2>&1; echo "baseline bench exit $?"
  cat "$O/bench_baseline.txt"
  for r in 1 2; do
    timeout 40 "$B/cuda/raycontact_bench_cuda" /tmp 272 | tail -1
    timeout 40 "$BASELINE_BENCH" /tmp 272 | tail -1
  done
fi
if ls "$B"/python/raycontact/_core*.so > /dev/null 2>&1; then
  echo "== Python: evaluate_many(device='cuda') against the CPU ($(python3 --version))"
  PYTHONPATH="$B/python" LD_LIBRARY_PATH="$B/lib:${LD_LIBRARY_PATH:-}" timeout 60 python3 - <<'PY'
import numpy as np, raycontact as rc
print("cuda_available", rc.cuda_available(), rc.cuda_status())
knee = "data/lenhart2015/lenhart2015-R-{}.stl"
tibia, femur = rc.read_mesh(knee.format("tibia-cartilage")), rc.read_mesh(knee.format("femur-cartilage"))
layer = rc.Layer(youngs_modulus=10e6, poissons_ratio=0.45, thickness=0.003)
pair = rc.ContactPair(tibia, femur, layer, layer, rc.ContactConfig(law="linear", min_proximity=0.0, max_proximity=0.02))
poses = np.stack([np.eye(4) for _ in range(64)])
for i in range(64):  # the tibia raised 0.5 to 1.76 mm (the pytest case's lift)
    poses[i, 1, 3] = 0.5e-3 + 0.02e-3 * i
gpu, cpu = pair.evaluate_many(poses, device="cuda"), pair.evaluate_many(poses)
worst = max(np.linalg.norm(g.total.force - c.total.force) / np.linalg.norm(c.total.force) for g, c in zip(gpu, cpu))
same = all(g.total.contacting_faces == c.total.contacting_faces for g, c in zip(gpu, cpu))
print("64 poses: same contacting faces", same, "worst relative force difference", worst)
import time
for dev in ("cuda", "cpu"):
    t = time.perf_counter(); pair.evaluate_many(poses, device=dev); print(dev, "64 poses", round((time.perf_counter() - t) * 1e3, 2), "ms")
PY
  echo "python exit $?"
fi
echo "== harness"
timeout 100 "$B/bench/raycontact-harness" --no-plots --brute-cap 5 --out "$O/harness" "$@" > "$O/harness/log.txt" 2>&1; echo "harness exit $?"
grep -E "converged|GPU|at 2.6" "$O/harness/harness.md" | cut -c1-300
