#!/usr/bin/env python3
"""The real knee from Python: press the tibia into the femur in 0.1 mm steps, plot the contact
force against the displacement, and draw the tibial pressure map at the deepest step.

usage: knee_sweep.py [OUT_DIR]   (needs the raycontact module on PYTHONPATH and matplotlib)
"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import PolyCollection
import numpy as np

import raycontact as rc

here = os.path.dirname(os.path.abspath(__file__))
knee = os.environ.get("RAYCONTACT_KNEE_DIR", os.path.join(here, "..", "..", "data", "lenhart2015"))
out = sys.argv[1] if len(sys.argv) > 1 else "results-python"
os.makedirs(out, exist_ok=True)

# The Lenhart model's contact: E = 10 MPa, nu = 0.45, 3 mm per layer, linear law, window 0..20 mm.
tibia = rc.read_mesh(f"{knee}/lenhart2015-R-tibia-cartilage.stl")
femur = rc.read_mesh(f"{knee}/lenhart2015-R-femur-cartilage.stl")
layer = rc.Layer(youngs_modulus=10e6, poissons_ratio=0.45, thickness=3e-3)
pair = rc.ContactPair(tibia, femur, layer, layer,
                      rc.ContactConfig(law="linear", min_proximity=0.0, max_proximity=0.02),
                      regions=(tibia.centroids[:, 2] > 0).astype(int))  # 0 medial, 1 lateral
lifts = np.arange(0.0, 1.01e-3, 1e-4)                     # tibia up along the femur's y, m
poses = np.repeat(np.eye(4)[None], len(lifts), axis=0)
poses[:, 1, 3] = lifts
reports = pair.evaluate_many(poses)                       # all cores, one call
force = np.array([-r.total.force[1] for r in reports])    # N, compressive
medial = np.array([-r.regions[0].force[1] for r in reports])

fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
ax[0].plot(lifts * 1e3, force, "o-", label="total")
ax[0].plot(lifts * 1e3, medial, "s--", label="medial")
ax[0].plot(lifts * 1e3, force - medial, "^--", label="lateral")
ax[0].set(xlabel="tibia displacement into the femur (mm)", ylabel="contact force (N)",
          title="Lenhart knee, linear law, E = 10 MPa")
ax[0].legend()
deep = pair.evaluate(poses[-1])                           # per-face arrays: pressure (Pa)
tri = tibia.vertices[tibia.faces][:, :, [2, 0]] * 1e3     # top view: z (lateral) right, x (anterior) up
cells = PolyCollection(tri, array=deep.pressure * 1e-6, cmap="inferno", edgecolors="none")
ax[1].add_collection(cells)
ax[1].autoscale_view()
ax[1].set_aspect("equal")
ax[1].set(xlabel="z, lateral (mm)", ylabel="x, anterior (mm)",
          title=f"tibial pressure at {lifts[-1] * 1e3:.1f} mm (max {deep.total.max_pressure * 1e-6:.1f} MPa)")
fig.colorbar(cells, ax=ax[1], label="pressure (MPa)")
fig.tight_layout()
fig.savefig(os.path.join(out, "knee_sweep.png"), dpi=110)
rc.write_vtp(os.path.join(out, "tibia_pressure.vtp"), tibia, poses[-1],
             {"pressure_Pa": deep.pressure, "depth_m": deep.depth})
print(f"force at {lifts[-1] * 1e3:.1f} mm: {force[-1]:.0f} N (medial {100 * medial[-1] / force[-1]:.0f} %); "
      f"wrote {out}/knee_sweep.png and tibia_pressure.vtp")
sys.exit(0 if np.all(np.diff(force) >= 0) and force[-1] > 1000 else 1)  # monotone, loaded
