#!/usr/bin/env python3
"""Runs every fenced code block of README.md as written (ctest readme_blocks), so the README
cannot drift from the code. A block runs in a fresh folder holding links to the repository's
data/ and apps/ and to the build folder as build/:
  cpp     compiled against include/ (g++ -std=c++17 -O2 -Iinclude -I/usr/include/eigen3 -pthread)
          and run; it must exit 0, print something and print no warning;
  python  run by this interpreter with the build's module on PYTHONPATH; it must exit 0;
  sh      run by bash -e; it must exit 0.
A block that cannot run here says why in the comment line just above it:
  <!-- readme-test: skip REASON -->
and is listed with its reason. `--main` prints the first sh block (the README's main job) with a
leading `sudo ` removed when running as root, for .ci/run to execute.

usage: check_readme.py README BUILD_DIR [--only N]    |    check_readme.py README --main
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time


def blocks(readme):
    """(line, language, text, skip reason or None) of each fenced block."""
    lines = open(readme).read().split("\n")
    out, i = [], 0
    while i < len(lines):
        m = re.match(r"^```(\w*)\s*$", lines[i])
        if not m:
            i += 1
            continue
        lang, start = m.group(1), i
        skip = None
        if start > 0:
            s = re.match(r"^<!-- readme-test: skip (.+) -->$", lines[start - 1].strip())
            skip = s.group(1) if s else None
        j = i + 1
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        if j == len(lines):
            raise SystemExit(f"{readme}:{start + 1}: unterminated code block")
        out.append((start + 1, lang, "\n".join(lines[i + 1:j]) + "\n", skip))
        i = j + 1
    return out


def main():
    if len(sys.argv) == 3 and sys.argv[2] == "--main":
        text = next(t for _, lang, t, _ in blocks(sys.argv[1]) if lang == "sh")
        if os.geteuid() == 0:
            text = re.sub(r"^sudo ", "", text)
        print(text, end="")
        return 0
    readme, build = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    only = int(sys.argv[sys.argv.index("--only") + 1]) if "--only" in sys.argv else None
    repo = os.path.dirname(readme)
    failures, ran, skipped = [], 0, []
    for line, lang, text, skip in blocks(readme):
        if only is not None and line != only:
            continue
        where = f"README.md:{line} ({lang or 'plain'})"
        if skip:
            skipped.append(f"{where}: {skip}")
            continue
        if lang not in ("cpp", "python", "sh"):
            failures.append(f"{where}: a block this test cannot run and no skip reason above it")
            continue
        work = tempfile.mkdtemp(prefix="readme-")
        for name in ("data", "apps", "include", "python", "examples"):
            os.symlink(os.path.join(repo, name), os.path.join(work, name))
        os.symlink(build, os.path.join(work, "build"))
        env = dict(os.environ)
        env["PYTHONPATH"] = os.path.join(build, "python") + os.pathsep + env.get("PYTHONPATH", "")
        env["MPLBACKEND"] = "Agg"
        # `python3` in a block is this interpreter's (Debian's, with the module's numpy and
        # matplotlib), not a pyenv or conda one first on PATH.
        env["PATH"] = os.path.dirname(sys.executable) + os.pathsep + env.get("PATH", "")
        t0 = time.time()
        if lang == "cpp":
            src = os.path.join(work, "example.cpp")
            open(src, "w").write(text)
            cc = subprocess.run(["g++", "-std=c++17", "-O2", "-Iinclude", "-I/usr/include/eigen3",
                                 src, "-o", os.path.join(work, "example"), "-pthread"],
                                cwd=work, capture_output=True, text=True)
            if cc.returncode != 0:
                failures.append(f"{where}: does not compile:\n{cc.stderr[-3000:]}")
                continue
            r = subprocess.run([os.path.join(work, "example")], cwd=work, capture_output=True,
                               text=True, timeout=300)
            ok = r.returncode == 0 and r.stdout.strip() and "warning" not in r.stdout + r.stderr
        elif lang == "python":
            r = subprocess.run([sys.executable, "-c", text], cwd=work, env=env, capture_output=True,
                               text=True, timeout=600)
            ok = r.returncode == 0
        else:
            r = subprocess.run(["bash", "-e", "-c", text], cwd=work, env=env, capture_output=True,
                               text=True, timeout=900)
            ok = r.returncode == 0
        ran += 1
        out = (r.stdout + r.stderr).strip().split("\n")
        print(f"== {where}: exit {r.returncode}, {time.time() - t0:.1f} s; last lines:")
        for x in out[-6:]:
            print("   " + x[:200])
        if not ok:
            failures.append(f"{where}: exit {r.returncode}\n{(r.stdout + r.stderr)[-3000:]}")
        shutil.rmtree(work, ignore_errors=True)
    for s in skipped:
        print(f"skipped {s}")
    print(f"check_readme: {ran} blocks run, {len(skipped)} skipped with a reason, {len(failures)} failed")
    for f in failures:
        print("FAILED " + f)
    return 1 if failures or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
