#!/usr/bin/env python3
"""takt's predicted motion times against public time-parameterisation tools.

Reads the JSON of `takt bench motion CELL SOL` (a file, or stdin with "-") and
parameterises every segment of the executed path again:

- TOPP-RA (PyPI `toppra`): the time-optimal parameterisation of the straight joint-space
  segment under the robot's joint velocity and acceleration limits, rest to rest;
- Ruckig (PyPI `ruckig`): the jerk-limited, phase-synchronised (straight-line) motion
  under velocity, acceleration and jerk limits, rest to rest.

Both tools see only the joints and the limits that `takt bench motion` prints (the same
numbers takt uses), never takt's times. Prints a JSON summary per robot and the cycle,
and with --markdown a table row. Not part of CI: a benchmark script.

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install toppra ruckig numpy
    takt bench motion p4.cell.json p4.solution.json > p4.motion.json
    /tmp/venv/bin/python benches/motion_reference.py p4.motion.json
"""
import argparse
import json
import math
import sys

import numpy as np


def toppra_time(q0, q1, v, a, gridpoints):
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    q0, q1 = np.radians(q0), np.radians(q1)
    if np.max(np.abs(q1 - q0)) < 1e-12:
        return 0.0
    # Collinear, evenly spaced waypoints: the spline is the straight segment itself.
    ss = np.linspace(0.0, 1.0, 5)
    way = np.array([q0 + s * (q1 - q0) for s in ss])
    path = toppra.SplineInterpolator(ss, way)
    vlim = np.radians(np.array(v))
    alim = np.radians(np.array(a))
    pc_vel = constraint.JointVelocityConstraint(np.vstack([-vlim, vlim]).T)
    pc_acc = constraint.JointAccelerationConstraint(np.vstack([-alim, alim]).T)
    inst = algo.TOPPRA([pc_vel, pc_acc], path, gridpoints=np.linspace(0, 1, gridpoints + 1), parametrizer="ParametrizeConstAccel")
    traj = inst.compute_trajectory(0, 0)
    if traj is None:
        raise RuntimeError("TOPP-RA found no parameterisation")
    return float(traj.duration)


def ruckig_time(q0, q1, v, a, j, phase=True):
    from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory

    q0, q1 = np.radians(q0), np.radians(q1)
    if np.max(np.abs(q1 - q0)) < 1e-12:
        return 0.0
    otg = Ruckig(6)
    inp = InputParameter(6)
    inp.current_position = list(q0)
    inp.current_velocity = [0.0] * 6
    inp.current_acceleration = [0.0] * 6
    inp.target_position = list(q1)
    inp.target_velocity = [0.0] * 6
    inp.target_acceleration = [0.0] * 6
    inp.max_velocity = list(np.radians(v))
    inp.max_acceleration = list(np.radians(a))
    inp.max_jerk = list(np.radians(j))
    inp.synchronization = Synchronization.Phase if phase else Synchronization.Time
    traj = Trajectory(6)
    res = otg.calculate(inp, traj)
    if res not in (Result.Working, Result.Finished):
        raise RuntimeError(f"Ruckig failed: {res}")
    return float(traj.duration)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("motion_json", help="output of `takt bench motion` (or - for stdin)")
    ap.add_argument("--scurve-json", help="output of `takt bench motion ... --metric s-curve` for the Ruckig comparison")
    ap.add_argument("--gridpoints", type=int, default=1000, help="TOPP-RA grid points per segment")
    ap.add_argument("--markdown", metavar="LABEL", help="also print a Markdown table row labelled LABEL")
    args = ap.parse_args()
    text = sys.stdin.read() if args.motion_json == "-" else open(args.motion_json).read()
    bench = json.loads(text)
    scurve = json.load(open(args.scurve_json)) if args.scurve_json else None

    out = {"cell": bench["cell"], "metric": bench["metric"], "robots": []}
    cyc = {"takt": 0.0, "toppra": 0.0, "takt_scurve": 0.0, "ruckig": 0.0, "internal": 0.0}
    worst_seg = 0.0
    for k, r in enumerate(bench["robots"]):
        lim = r["limits"]
        v, a, j = lim["velocity_deg_s"], lim["acceleration_deg_s2"], lim["jerk_deg_s3"]
        t_takt = t_topp = t_ruck = t_sc = 0.0
        for i, seg in enumerate(r["segments"]):
            tt = toppra_time(seg["joints_from"], seg["joints_to"], v, a, args.gridpoints)
            t_topp += tt
            t_takt += seg["takt"]
            if tt > 1e-3:
                worst_seg = max(worst_seg, abs(seg["takt"] / tt - 1.0))
            if scurve is not None:
                tr = ruckig_time(seg["joints_from"], seg["joints_to"], v, a, j)
                t_ruck += tr
                t_sc += scurve["robots"][k]["segments"][i]["takt"]
        p = r["process_time"] + r.get("wait_time", 0.0)  # process and planned waits: the same under every model
        row = {"name": r["name"], "takt_busy": t_takt + p, "toppra_busy": t_topp + p, "internal_reference_busy": r["reference_busy_time"]}
        if scurve is not None:
            row.update({"takt_scurve_busy": t_sc + p, "ruckig_busy": t_ruck + p})
        out["robots"].append(row)
        cyc["takt"] = max(cyc["takt"], t_takt + p)
        cyc["toppra"] = max(cyc["toppra"], t_topp + p)
        cyc["internal"] = max(cyc["internal"], r["reference_busy_time"])
        if scurve is not None:
            cyc["takt_scurve"] = max(cyc["takt_scurve"], t_sc + p)
            cyc["ruckig"] = max(cyc["ruckig"], t_ruck + p)
    out["cycle"] = cyc
    out["takt_over_toppra"] = cyc["takt"] / cyc["toppra"] if cyc["toppra"] > 0 else math.nan
    out["worst_segment_deviation"] = worst_seg
    if scurve is not None:
        out["scurve_over_ruckig"] = cyc["takt_scurve"] / cyc["ruckig"] if cyc["ruckig"] > 0 else math.nan
    print(json.dumps(out, indent=1))
    if args.markdown:
        seg = sum(len(r["segments"]) for r in bench["robots"])
        ruck = f"{cyc['takt_scurve']:.3f} | {cyc['ruckig']:.3f} | {out['scurve_over_ruckig']:.4f}" if scurve else "— | — | —"
        print(
            f"| {args.markdown} | {seg} | {bench['file_cycle_time']:.3f} | {cyc['takt']:.3f} | {cyc['internal']:.3f} | {cyc['toppra']:.3f} | "
            f"{out['takt_over_toppra']:.4f} | {100 * worst_seg:.2f} % | {ruck} |"
        )


if __name__ == "__main__":
    main()
