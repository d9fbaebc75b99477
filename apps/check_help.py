#!/usr/bin/env python3
"""Every command and subcommand of the programs answers --help with exit status 0 and lists each of
its options, and --version prints the one version string (include/raycontact/core/version.hpp).

    check_help.py SOURCE_DIR RAYCONTACT RAYCONTACT_GAIT [RAYCONTACT_HARNESS]

The option lists below are what each command accepts; a command that loses an option from its help,
or a --help that fails or is taken for an argument, fails this test.
"""
import os
import re
import subprocess
import sys

COMMANDS = {
    ("raycontact",): ["--version"],
    ("raycontact", "contact"): [
        "--casting", "--target", "--casting-bone", "--target-bone", "--units", "--translate",
        "--rotate-xyz", "--pose", "--joint-zxy", "--frame", "--E", "--nu", "--thickness",
        "--casting-E", "--target-E", "--casting-nu", "--target-nu", "--casting-thickness",
        "--target-thickness", "--law", "--lumped", "--two-layer", "--min-proximity",
        "--max-proximity", "--facing-only", "--regions", "--moment-point", "--vtp", "--json",
        "--threads", "--tree"],
    ("raycontact", "mesh-info"): ["FILE", "--units", "--against", "--json"],
    ("raycontact", "demo"): ["--out", "--quick"],
    ("raycontact", "joint-mechanics"): ["MODEL", "MOTION", "--out", "--contacts", "--frames",
                                        "--casting-only", "--vtp", "--quiet", "--jam-labels", "--settings",
                                        "--h5", "--ligaments", "--muscles", "--no-vtp", "--vtp-layout"],
    ("raycontact-gait",): ["--out", "--frames", "--density", "--real-knee", "--fd-stiffness",
                           "--compare-stiffness", "--paper-contact", "--no-vtp", "--no-plots",
                           "--quiet", "--version", "study"],
    ("raycontact-gait", "study"): ["plan", "run", "status", "collect"],
    ("raycontact-gait", "study", "plan"): ["MANIFEST", "--out", "--chunk", "--throttle"],
    ("raycontact-gait", "study", "run"): ["STUDY", "--index", "--chunk", "--all", "--missing",
                                          "--jobs", "--batch", "--gpu", "--quiet"],
    ("raycontact-gait", "study", "status"): ["STUDY"],
    ("raycontact-gait", "study", "collect"): ["STUDY", "--no-plots"],
    ("raycontact-harness",): [
        "--quick", "--out", "--pair", "--real-knee", "--knee-dir", "--casting", "--target",
        "--casting-bone", "--target-bone", "--offset", "--axis", "--densities", "--levels",
        "--min-density", "--max-density", "--body-mass", "--bw", "--load", "--E", "--nu", "--law",
        "--brute-cap", "--census-rays", "--threads", "--no-plots", "--version"],
}


def main(argv):
    source, programs = argv[1], dict(zip(("raycontact", "raycontact-gait", "raycontact-harness"), argv[2:]))
    with open(os.path.join(source, "include", "raycontact", "core", "version.hpp")) as fh:
        version = re.search(r'#define RAYCONTACT_VERSION "([0-9.]+)"', fh.read()).group(1)
    failures, checked = [], 0
    for command, options in COMMANDS.items():
        exe = programs.get(command[0])
        if exe is None:
            continue
        if command == ("raycontact-gait", "study") or command[:2] == ("raycontact-gait", "study"):
            probe = subprocess.run([exe, "study", "--help"], capture_output=True, text=True)
            if "needs toml++" in probe.stdout + probe.stderr:
                continue  # a build without studies
        p = subprocess.run([exe, *command[1:], "--help"], capture_output=True, text=True)
        name = " ".join(command)
        checked += 1
        if p.returncode != 0:
            failures.append(f"{name} --help: exit status {p.returncode}: {p.stderr.strip()}")
            continue
        missing = [o for o in options if not re.search(r"(^|[\s,])" + re.escape(o) + r"(\s|$)", p.stdout, re.M)]
        if missing:
            failures.append(f"{name} --help does not list {', '.join(missing)}")
    for prog, exe in programs.items():
        p = subprocess.run([exe, "--version"], capture_output=True, text=True)
        checked += 1
        if p.returncode != 0 or p.stdout.strip() != version:
            failures.append(f"{prog} --version: exit {p.returncode}, printed '{p.stdout.strip()}', expected {version}")
    for f in failures:
        print("FAIL", f)
    print(f"check_help: {checked} commands checked, {len(failures)} failures (version {version})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
