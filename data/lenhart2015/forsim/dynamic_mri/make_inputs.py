#!/usr/bin/env python3
"""Writes the inputs of the dynamic-MRI forward simulations (issue 28 item 4) beside this script.

The set-up is OpenSim JAM's, jam-resources 73306a0, matlab/example/Validation/knee_healthy/
exampleValidationHealthyKnee.m (Apache-2.0), transcribed:
- time 0 to 5 s in 0.01 s steps: a 1 s settle, then two 0.5 Hz flexion-extension cycles;
- prescribed coordinates (degrees): pelvis_tilt 90 and pelvis_ty 1 m (the subject supine, as in
  the scanner), hip_flex_r 20, ankle_flex_r -30, knee_flex_r from 0 to 5 deg over the first 0.5 s
  (linspace(0, 5, 50)), 5 deg to 1 s, then 5 + 20 (1 + cos(pi tp + pi)) for tp = t - 1
  (5 to 45 deg and back every 2 s);
- the loads on tibia_r (expressed in tibia_r, at 0.35 m below its origin, along its x axis), zero
  for the first second and then F = M cos(pi tp) / 0.35 - 3 / 0.35 N: inertia M = 15 N m, elastic
  M = -17 N m (JAM's inputs.inertia_magnitude and inputs.elastic_magnitude);
- the forward simulation: muscles at a constant 2 % control (JAM: passive) with compliant tendons
  and activation dynamics (JAM's useTendonCompliance, useActivationDynamics), the 11 knee and
  patella secondary coordinates unconstrained, integrator accuracy 1e-2 as in JAM's script, report
  every 0.01 s. Difference from JAM's script: the inertia and elastic conditions are forward
  simulations here too (JAM's script solves them with COMAK).
Run it again to regenerate the files (no dependencies beyond Python 3).
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
STEP = 0.01
N = 501  # 0 to 5 s


def knee_flexion(i):
    if i < 50:
        return 5.0 * i / 49  # linspace(0, 5, 50)
    if i < 100:
        return 5.0
    tp = (i - 100) * STEP
    return 5.0 + 20.0 * (1.0 + math.cos(math.pi * tp + math.pi))


def load(i, magnitude):
    if i < 100:
        return 0.0
    tp = (i - 100) * STEP
    return magnitude * math.cos(math.pi * tp) / 0.35 - 3.0 / 0.35


def write_sto(path, title, columns, rows, in_degrees):
    with open(path, "w") as f:
        f.write(f"{title}\nversion=1\nnRows={len(rows)}\nnColumns={len(columns)}\n")
        f.write(f"inDegrees={'yes' if in_degrees else 'no'}\nendheader\n")
        f.write("\t".join(columns) + "\n")
        for r in rows:
            f.write("\t".join(f"{v:.10g}" for v in r) + "\n")


def main():
    times = [i * STEP for i in range(N)]
    write_sto(os.path.join(HERE, "prescribed_coordinates.sto"), "prescribed_coordinates",
              ["time", "pelvis_tilt", "pelvis_ty", "hip_flex_r", "knee_flex_r", "ankle_flex_r"],
              [[t, 90.0, 1.0, 20.0, knee_flexion(i), -30.0] for i, t in enumerate(times)], True)
    for name, magnitude in (("inertia", 15.0), ("elastic", -17.0)):
        write_sto(os.path.join(HERE, f"{name}_load.sto"), f"{name}_load",
                  ["time"] + [f"external_force_v{a}" for a in "xyz"] + [f"external_force_p{a}" for a in "xyz"]
                  + [f"external_torque_{a}" for a in "xyz"],
                  [[t, load(i, magnitude), 0, 0, 0, -0.35, 0, 0, 0, 0] for i, t in enumerate(times)], False)
        with open(os.path.join(HERE, f"{name}_external_load.xml"), "w") as f:
            f.write(f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
	<ExternalLoads name="{name}_external_load">
		<objects>
			<ExternalForce name="{name}_force">
				<applied_to_body>tibia_r</applied_to_body>
				<force_expressed_in_body>tibia_r</force_expressed_in_body>
				<point_expressed_in_body>tibia_r</point_expressed_in_body>
				<force_identifier>external_force_v</force_identifier>
				<point_identifier>external_force_p</point_identifier>
				<torque_identifier>external_torque_</torque_identifier>
			</ExternalForce>
		</objects>
		<groups />
		<datafile>{name}_load.sto</datafile>
	</ExternalLoads>
</OpenSimDocument>
""")
    coordinates = [f"/jointset/knee_r/knee_{c}_r" for c in ("add", "rot", "tx", "ty", "tz")] + \
                  [f"/jointset/pf_r/pf_{c}_r" for c in ("flex", "rot", "tilt", "tx", "ty", "tz")]
    for name in ("passive", "inertia", "elastic"):
        loads = "" if name == "passive" else f"{name}_external_load.xml"
        unconstrained = "\n".join("\t\t\t" + c for c in coordinates)
        with open(os.path.join(HERE, f"{name}_forsim_settings.xml"), "w") as f:
            f.write(f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
	<ForsimTool>
		<model_file>../../lenhart2015.osim</model_file>
		<results_directory>results</results_directory>
		<results_file_basename>{name}</results_file_basename>
		<start_time>-1</start_time>
		<stop_time>-1</stop_time>
		<minimum_time_step>-1</minimum_time_step>
		<maximum_time_step>0.01</maximum_time_step>
		<report_time_step>0.01</report_time_step>
		<integrator_accuracy>1e-2</integrator_accuracy>
		<internal_step_limit>10000</internal_step_limit>
		<constant_muscle_control>0.02</constant_muscle_control>
		<ignore_activation_dynamics>false</ignore_activation_dynamics>
		<ignore_tendon_compliance>false</ignore_tendon_compliance>
		<unconstrained_coordinates>
{unconstrained}
		</unconstrained_coordinates>
		<actuator_input_file></actuator_input_file>
		<external_loads_file>{loads}</external_loads_file>
		<prescribed_coordinates_file>prescribed_coordinates.sto</prescribed_coordinates_file>
		<use_visualizer>false</use_visualizer>
		<verbose>0</verbose>
	</ForsimTool>
</OpenSimDocument>
""")


if __name__ == "__main__":
    main()
