#!/usr/bin/env python3
"""End-to-end checks of gait studies (ctest gait_study_local, gait_study_slurm).

study_ci.py local GAIT MANIFEST WORKDIR
    plan; run --all --jobs 2; status; collect: every variant done, the table, curves and
    sensitivity complete, the plots written (with matplotlib); then the same study run task by
    task in chunks of 3 (as a Slurm array would), and in lockstep batches of 4 (run --batch 4,
    the GPU's machinery evaluated on the host), collects to byte-identical tables.
study_ci.py slurm GAIT MANIFEST WORKDIR
    needs a running Slurm (SLURM_CONF; .ci/slurm.sh starts one): plans the study, submits its
    array (at most 2 tasks at once), cancels one task while it runs with scancel, waits for the
    array, finds that variant missing, completes it with run --missing, and checks that the
    collected table and curves equal a local run --all of the same manifest byte for byte.
    Exits 77 (ctest: skipped) when RAYCONTACT_SLURM is not 1 or sbatch is missing.
"""
import csv
import importlib.util
import os
import shutil
import subprocess
import sys
import time


def fail(msg):
    print(f"study_ci.py: FAIL: {msg}")
    sys.exit(1)


def run(*cmd, ok=(0,)):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode not in ok:
        fail(f"{' '.join(cmd)} exited {p.returncode}:\n{p.stdout}\n{p.stderr}")
    return p.stdout


def read(path):
    with open(path, "rb") as f:
        return f.read()


def check_collected(study, n_variants):
    rows = list(csv.DictReader(open(os.path.join(study, "table.csv"), newline="")))
    if len(rows) != n_variants:
        fail(f"table.csv has {len(rows)} rows for {n_variants} variants")
    if any(r["status"] != "ok" for r in rows):
        fail("a variant did not converge: " + str([r["variant"] for r in rows if r["status"] != "ok"]))
    for r in rows:
        if not 1.0 < float(r["tf_peak2_bw"]) < 6.0 or not 0.5 < float(r["medial_share"]) < 1.0:
            fail(f"variant {r['variant']}: implausible outputs {r}")
    curves = list(csv.DictReader(open(os.path.join(study, "curves.csv"), newline="")))
    frames = len(curves) // n_variants
    if frames < 2 or len(curves) != frames * n_variants:
        fail(f"curves.csv has {len(curves)} rows for {n_variants} variants")
    sens = list(csv.DictReader(open(os.path.join(study, "sensitivity.csv"), newline="")))
    variants = list(csv.DictReader(open(os.path.join(study, "variants.csv"), newline="")))
    if list(dict.fromkeys(s["input"] for s in sens)) != [k for k in variants[0] if k != "variant"]:
        fail("sensitivity.csv does not list every input")
    load = next((s for s in sens if s["input"] == "load" and s["output"] == "tf_peak2_bw"), None)
    if load is not None and not float(load["spearman"]) > 0.5:
        fail(f"the load scale should drive the push-off peak (rho {load['spearman']})")
    if any(int(s["n"]) != n_variants for s in sens):
        fail("sensitivity.csv: n is not the number of converged variants")
    if importlib.util.find_spec("matplotlib"):
        for png in ("bands.png", "sensitivity.png"):
            if not os.path.exists(os.path.join(study, png)):
                fail(f"{png} missing")
    return rows


def same_as(gait, manifest, study, run_args, reference, why):
    """Plans `study`, runs it with run_args, collects, and fails unless its table and curves equal
    those of `reference` byte for byte."""
    shutil.rmtree(study, ignore_errors=True)
    run(gait, "study", "plan", manifest, "--out", study)
    run(gait, "study", "run", study, *run_args, "--quiet")
    run(gait, "study", "collect", study, "--no-plots")
    for f in ("table.csv", "curves.csv"):
        if read(os.path.join(study, f)) != read(os.path.join(reference, f)):
            fail(f"{f}: {why}")


def local(gait, manifest, work):
    a, b = os.path.join(work, "all"), os.path.join(work, "chunks")
    for d in (a, b):
        shutil.rmtree(d, ignore_errors=True)
    run(gait, "study", "plan", manifest, "--out", a)
    n = len(read(os.path.join(a, "variants.csv")).decode().splitlines()) - 1
    run(gait, "study", "run", a, "--all", "--jobs", "2", "--quiet")
    status = run(gait, "study", "status", a)
    if f"{n} done, 0 failed, 0 missing" not in status:
        fail(status)
    p = subprocess.run([gait, "study", "collect", a], capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"collect exited {p.returncode}: {p.stderr}")
    check_collected(a, n)
    if n < 10 * 5 and "warning [few_variants]" not in p.stderr:  # 5 inputs in example.toml
        fail(f"collect of {n} variants for 5 inputs did not warn: {p.stderr!r}")
    # The same study run task by task in chunks of 3, as an array would.
    run(gait, "study", "plan", manifest, "--out", b, "--chunk", "3")
    for task in range((n + 2) // 3):
        env = dict(os.environ, SLURM_ARRAY_TASK_ID=str(task))
        p = subprocess.run([gait, "study", "run", b, "--chunk", "3", "--quiet"], env=env)
        if p.returncode != 0:
            fail(f"task {task} exited {p.returncode}")
    run(gait, "study", "collect", b, "--no-plots")
    for f in ("table.csv", "curves.csv", "sensitivity.csv"):
        if read(os.path.join(a, f)) != read(os.path.join(b, f)):
            fail(f"{f}: run --all and chunked tasks differ")
    # Lockstep batches (the GPU's machinery, with the host evaluating each batch).
    same_as(gait, manifest, os.path.join(work, "lockstep"), ["--all", "--batch", "4"], a,
            "run --all and lockstep batches of 4 differ")
    gpu_module(gait, a, work)
    print(f"study_ci.py: local study ok ({n} variants; --all --jobs 2 equals chunks of 3 and lockstep "
          f"batches of 4 byte for byte)")


def gpu_module(gait, study, work):
    """run --gpu loads the GPU study module (apps/gait/study/gpu_module.hpp): a copy of the program
    without the module beside it says which paths it tried; the build tree's program loads the
    module where the CUDA component was built (then, without a device, the module's own error)."""
    alone = os.path.join(work, "alone")
    shutil.rmtree(alone, ignore_errors=True)
    os.makedirs(alone)
    copy = shutil.copy(gait, alone)
    env = {k: v for k, v in os.environ.items() if k != "RAYCONTACT_GAIT_GPU_MODULE"}
    p = subprocess.run([copy, "study", "run", study, "--index", "0", "--gpu", "--quiet"],
                       capture_output=True, text=True, env=env)
    if p.returncode == 0 or "could not be loaded" not in p.stderr or \
            os.path.join(alone, "libraycontact_gait_gpu.so") + ": no such file" not in p.stderr:
        fail(f"--gpu without the module: exit {p.returncode}, {p.stderr!r}")
    module = os.path.join(os.path.dirname(gait), "libraycontact_gait_gpu.so")
    if not os.path.exists(module):
        print("study_ci.py: no GPU module in this build (no CUDA component): --gpu says so")
        return
    p = subprocess.run([gait, "study", "run", study, "--index", "0", "--gpu", "--quiet"],
                       capture_output=True, text=True, env=env)
    if "could not be loaded" in p.stderr:
        fail(f"--gpu did not load the built module {module}: {p.stderr!r}")
    if p.returncode != 0 and "--gpu: " not in p.stderr:
        fail(f"--gpu with the module failed without the module's device message: {p.stderr!r}")
    print(f"study_ci.py: --gpu loads {module} ({'ran' if p.returncode == 0 else p.stderr.strip()})")


def squeue(job):
    out = subprocess.run(["squeue", "-h", "-r", "-j", job, "-o", "%i %t"], capture_output=True, text=True)
    return [line.split() for line in out.stdout.splitlines() if line.strip()]


def slurm(gait, manifest, work):
    if os.environ.get("RAYCONTACT_SLURM") != "1" or not shutil.which("sbatch"):
        print("study_ci.py: skipped (needs a Slurm cluster: RAYCONTACT_SLURM=1, see .ci/slurm.sh)")
        sys.exit(77)
    s, ref = os.path.join(work, "slurm"), os.path.join(work, "reference")
    for d in (s, ref):
        shutil.rmtree(d, ignore_errors=True)
    run(gait, "study", "plan", manifest, "--out", s, "--throttle", "2")
    n = len(read(os.path.join(s, "variants.csv")).decode().splitlines()) - 1
    t0 = time.time()
    job = run("sbatch", "--parsable", os.path.join(s, "slurm.sbatch")).strip().split(";")[0]
    cancelled, first_seen = None, {}
    while True:
        tasks = squeue(job)
        if not tasks:
            break
        now = time.time()
        for t in tasks:
            if t[1] == "R" and "_" in t[0]:
                first_seen.setdefault(t[0], now)
        if cancelled is None:
            # Cancel a task (not the first two) seen running for 0.1-0.4 s: a variant takes about
            # a second, so it is mid-cycle.
            for tid, seen in first_seen.items():
                if int(tid.split("_")[1]) >= 2 and 0.1 <= now - seen < 0.4 and [tid, "R"] in tasks:
                    cancelled = tid
                    run("scancel", tid)
                    break
        time.sleep(0.05)
    wall = time.time() - t0
    if cancelled is None:
        fail("no task was caught running to cancel")
    index = int(cancelled.split("_")[1])
    status = run(gait, "study", "status", s, ok=(3,))
    if f"missing: {index}" not in status and f" {index}" not in status.split("missing:")[-1]:
        fail(f"the cancelled task's variant {index} is not missing:\n{status}")
    leftovers = [e for e in os.listdir(os.path.join(s, "runs")) if e == str(index)]
    if leftovers:
        fail(f"the cancelled variant {index} left a result folder")
    run(gait, "study", "run", s, "--missing", "--quiet")
    if f"{n} done, 0 failed, 0 missing" not in run(gait, "study", "status", s):
        fail("run --missing did not complete the study")
    run(gait, "study", "collect", s, "--no-plots")
    check_collected(s, n)
    same_as(gait, manifest, ref, ["--all", "--jobs", "2"], s, "the Slurm study differs from the local run --all")
    print(f"study_ci.py: Slurm study ok ({n} variants in {wall:.1f} s, 2 at a time; task {cancelled} "
          f"cancelled mid-run and completed by run --missing; table and curves equal the local "
          f"run --all byte for byte)")


if __name__ == "__main__":
    if len(sys.argv) != 5 or sys.argv[1] not in ("local", "slurm"):
        sys.exit("usage: study_ci.py local|slurm GAIT MANIFEST WORKDIR")
    {"local": local, "slurm": slurm}[sys.argv[1]](*sys.argv[2:])
