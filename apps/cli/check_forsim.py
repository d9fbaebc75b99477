#!/usr/bin/env python3
"""`raycontact forsim` on JAM's passive flexion settings against JAM's own result (ForsimTool,
opensim-jam fb77705; data/lenhart2015/forsim/passive_flexion, every 5th report shipped).

Usage: check_forsim.py RAYCONTACT KNEE_DIR OUT [STOP [EXAMPLE]]

EXAMPLE: passive_flexion (default) or anterior_laxity (its external force on the tibia). Runs the
command to STOP s (default 0.5; 0: the whole example) and compares, at JAM's reports up to STOP: the knee's and
patella's 11 secondary coordinates (RMS, issue 28's target: 1 deg and 1 mm), every ligament's
force (worst difference against 10 % of its peak), each contact's force magnitude (worst relative
difference above 10 N against 10 %) and every muscle's force. Prints the numbers, exits 1 outside.
"""
import math
import os
import subprocess
import sys


def read_sto(path):
    with open(path) as f:
        lines = f.read().split("\n")
    i = next(k for k, l in enumerate(lines) if l.strip() == "endheader")
    cols = lines[i + 1].rstrip("\t").split("\t")
    rows = [[float(x) for x in l.rstrip("\t").split("\t")] for l in lines[i + 2:] if l.strip()]
    return cols, rows


def main():
    exe, knee, out = sys.argv[1:4]
    stop = float(sys.argv[4]) if len(sys.argv) > 4 else 0.5
    example = sys.argv[5] if len(sys.argv) > 5 else "passive_flexion"
    ref = os.path.join(knee, "forsim", example)
    cmd = [exe, "forsim", os.path.join(ref, "forsim_settings.xml"), "--out", out]
    if stop > 0:
        cmd += ["--stop", str(stop)]
    subprocess.run(cmd, check=True)
    sc, srows = read_sto(os.path.join(out, example + "_states.sto"))
    fc, frows = read_sto(os.path.join(out, example + "_ForceReporter_forces.sto"))
    jsc, jsrows = read_sto(os.path.join(ref, example + "_states.sto"))
    jfc, jfrows = read_sto(os.path.join(ref, example + "_ForceReporter_forces.sto"))
    ours_s = {round(r[0], 6): r for r in srows}
    ours_f = {round(r[0], 6): r for r in frows}
    times = [r[0] for r in jsrows if round(r[0], 6) in ours_s]
    print(f"compared at {len(times)} of JAM's reports, t = {times[0]:.2f} to {times[-1]:.2f} s")
    ok = True
    secondary = [c for c in jsc if c.endswith("/value") and ("/knee_r/" in c or "/pf_r/" in c) and "knee_flex_r" not in c]
    for c in secondary:
        jc, oc = jsc.index(c), sc.index(c)
        d = [ours_s[round(t, 6)][oc] - r[jc] for t, r in zip([r[0] for r in jsrows], jsrows) if round(t, 6) in ours_s]
        rot = any(k in c for k in ("flex", "add", "rot", "tilt"))
        scale = 180 / math.pi if rot else 1e3
        rms = math.sqrt(sum(x * x for x in d) / len(d)) * scale
        worst = max(abs(x) for x in d) * scale
        print(f"  {c.split('/')[-2]:<12} RMS {rms:.4f} worst {worst:.4f} {'deg' if rot else 'mm'}")
        ok &= rms <= 1.0
    def forces(cols, rows, ocols, orows_by_t, name):
        j, o = cols.index(name), ocols.index(name)
        return [(r[j], orows_by_t[round(r[0], 6)][o]) for r in rows if round(r[0], 6) in orows_by_t]
    worst_lig = (0.0, "")
    for c in jfc:
        if c.endswith(".force_total") and c in fc:
            pairs = forces(jfc, jfrows, fc, ours_f, c)
            peak = max(abs(a) for a, _ in pairs)
            if peak < 1:
                continue
            w = max(abs(a - b) for a, b in pairs) / peak
            worst_lig = max(worst_lig, (w, c))
    print(f"  ligaments: worst difference {100 * worst_lig[0]:.2f} % of the peak ({worst_lig[1]})")
    ok &= worst_lig[0] <= 0.10
    for contact in ("tf_contact", "pf_contact"):
        cols = [f"{contact}.casting.total.contact_force_{a}" for a in "xyz"]
        jw = [[r[jfc.index(c)] for c in cols] for r in jfrows if round(r[0], 6) in ours_f]
        ow = [[ours_f[round(r[0], 6)][fc.index(c)] for c in cols] for r in jfrows if round(r[0], 6) in ours_f]
        rel = max(abs(math.dist(a, [0, 0, 0]) - math.dist(b, [0, 0, 0])) / math.dist(a, [0, 0, 0])
                  for a, b in zip(jw, ow) if math.dist(a, [0, 0, 0]) > 10)
        vec = max(math.dist(a, b) for a, b in zip(jw, ow))
        peak = max(math.dist(a, [0, 0, 0]) for a in jw)
        print(f"  {contact}: worst force magnitude difference {100 * rel:.2f} %, worst vector difference {vec:.2f} N "
              f"(peak {peak:.1f} N; the casting mesh's frame, as JAM)")
        ok &= rel <= 0.10 and vec <= 0.10 * peak
    muscles = [c for c in jfc if "." not in c and c != "time" and c in fc]
    worst_mu = max((max(abs(a - b) for a, b in forces(jfc, jfrows, fc, ours_f, c)), c) for c in muscles)
    print(f"  muscles: worst force difference {worst_mu[0]:.3f} N ({worst_mu[1]})")
    print("PASS" if ok else "FAIL: outside issue 28's targets (1 deg / 1 mm RMS, 10 % of ligament peaks, 10 % contact force)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
