#!/usr/bin/env bash
# The GPU study of issue 15 on the device machine, from the repository root, with the CUDA build
# carried (gait built with the CUDA component; pugixml and toml++ shared libraries in BUILD/lib):
#   bash apps/gait/study/run_study_device.sh BUILD OUT compare|thousand
# compare: the GPU tests (stiffness and contact); 64 variants on the GPU in batches of 8 and
# 64 (twice, for determinism), the first 8 one at a time, and 64 on all host cores (--jobs N),
# tables and curves compared column
# by column with the CPU's; the first 8 on one core; the GPU benchmark.
# thousand: the 1,000-variant study (gpu1000.toml) on the GPU in one batch.
# SKIP_TESTS=1 / SKIP_BENCH=1 leave out the GPU tests / the benchmark (when the same call ran them).
set -uo pipefail
B=${1:-build-cuda}
O=${2:-${OUT:-out}}
export LD_LIBRARY_PATH="$B/lib:${LD_LIBRARY_PATH:-}"
G="$B/bin/raycontact-gait"
MODE=${3:-compare}
mkdir -p "$O"
S=/tmp/gpu_study
t() { local s=$(date +%s%N); "$@"; local e=$(date +%s%N); echo "  wall $(( (e - s) / 1000000 )) ms: ${*:2:6}"; }
if [ "$MODE" = thousand ]; then
  rm -rf $S; mkdir -p $S
  "$G" study plan apps/gait/study/gpu1000.toml --out $S/all > /dev/null || exit 1
  echo "== 1,000 variants on the GPU, one batch"
  t timeout 560 "$G" study run $S/all --all --gpu --batch 1000
  "$G" study status $S/all | head -3
  "$G" study collect $S/all --no-plots
  cp $S/all/table.csv "$O/table_1000.csv"
  exit 0
fi
{ nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv; nproc; lscpu | grep "Model name"; } > "$O/machine.txt" 2>&1
cat "$O/machine.txt"
if [ -z "${SKIP_TESTS:-}" ]; then  # SKIP_TESTS=1: the caller ran them (one device call, less time)
  echo "== GPU tests (stiffness and contact)"
  timeout 150 "$B/cuda/raycontact_cuda_tests" > "$O/cuda_tests.txt" 2>&1; echo "cuda tests exit $?"
  grep -E "test cases|assertions|FAILED|ERROR|stiffness" "$O/cuda_tests.txt" | head -20
fi
rm -rf $S; mkdir -p $S
"$G" study plan apps/gait/study/gpu1000.toml --out $S/ref > /dev/null || exit 1
for d in b1 b8 b64 b64again cpu cpu1; do cp -r $S/ref $S/$d; done
echo "== 64 variants: GPU batches 1, 8, 64; host $(nproc) cores"
t timeout 100 "$G" study run $S/b1 --index 0 --chunk 8 --gpu --batch 1
t timeout 100 "$G" study run $S/b8 --index 0 --chunk 64 --gpu --batch 8
t timeout 100 "$G" study run $S/b64 --index 0 --chunk 64 --gpu --batch 64
t timeout 100 "$G" study run $S/b64again --index 0 --chunk 64 --gpu --batch 64
t timeout 200 "$G" study run $S/cpu --index 0 --chunk 64 --jobs "$(nproc)" --quiet
echo "== 8 variants on one core"
t timeout 100 "$G" study run $S/cpu1 --index 0 --chunk 8 --jobs 1 --quiet
for d in b1 b8 b64 b64again cpu cpu1; do "$G" study collect $S/$d --no-plots > /dev/null 2>&1; done
python3 - "$S" <<'PY' > "$O/compare.txt" 2>&1
import csv, sys
S = sys.argv[1]
def table(d):
    return {r["variant"]: r for r in csv.DictReader(open(f"{S}/{d}/table.csv"))}
def curves(d):
    return list(csv.DictReader(open(f"{S}/{d}/curves.csv")))
def worst(a, b):
    w = 0.0
    for k in a:
        for col, x in a[k].items():
            if col in ("variant", "status"): continue
            y = float(b[k][col]); x = float(x)
            w = max(w, abs(x - y) / max(abs(y), 1e-6))
    return w
cpu = table("cpu")
print("variants in the CPU table:", len(cpu), "statuses:", sorted({r["status"] for r in cpu.values()}))
for d in ("b1", "b8", "b64"):
    g = table(d)
    print(d, "variants", len(g), "statuses", sorted({r["status"] for r in g.values()}),
          "worst relative difference to the CPU table:", worst(g, cpu))
    cc, cg = curves("cpu"), curves(d)
    w = max(abs(float(x[c]) - float(y[c])) / max(abs(float(y[c])), 1e-6)
            for x, y in zip(cg, cc) for c in x if c != "variant")
    print("   curves: worst relative difference", w, "rows", len(cg), len(cc))
print("b64 twice identical:", open(f"{S}/b64/table.csv").read() == open(f"{S}/b64again/table.csv").read(),
      open(f"{S}/b64/curves.csv").read() == open(f"{S}/b64again/curves.csv").read())
c1 = table("cpu1")
print("one core vs all cores identical (8 variants):", all(c1[k] == cpu[k] for k in c1))
PY
cat "$O/compare.txt"
cp $S/b64/table.csv "$O/table_b64.csv"; cp $S/cpu/table.csv "$O/table_cpu64.csv"
if [ -z "${SKIP_BENCH:-}" ]; then  # SKIP_BENCH=1: no timings this call
  echo "== GPU benchmark"
  timeout 150 "$B/cuda/raycontact_bench_cuda" "$O" > "$O/bench.txt" 2>&1; echo "bench exit $?"
  cat "$O/bench.txt"
fi
