"""Sweeps the duty factor β and reproduces Table 4.3 of the thesis (5 gait cycles in pure
rotation) on the kinematic simulation.

In pure rotation eq. 3.12 gives β = U_max / (|ω_y| r_max + U_max), so each yaw rate is one
β. For each, the robot walks 5 gait cycles from standing (the thesis's measure) with each
temporal kinematic margin: first-order (eq. 3.27), quadratic (the thesis's "higher-order",
eqs. 4.25–4.27) and exact. ω_y = 0.15 rad/s is Table 4.3's input; its row is printed as the
table and, with --check, compared with docs/results.md (made by hexplorer-tables from the
C++ library). Writes duty_factor_sweep.png (rotation in 5 cycles against β).

    python duty_factor_sweep.py [--out DIR] [--check docs/results.md]
"""
import argparse
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hexplorer  # noqa: E402

MARGINS = ["first", "quadratic", "exact"]
TABLE_WY = 0.15  # rad/s, Table 4.3


def five_cycles(robot, wy, margin):
    sim = hexplorer.Simulation(robot, "kinematic", margin=margin)
    sim.run(cycles=5, commands=hexplorer.BodyInputs(wy=wy))
    return sim.report()


def table_4_3_from(path):
    """The 'ours' columns of docs/results.md's Table 4.3: {measure: [first, quadratic, exact]}."""
    text = open(path).read().split("### Table 4.3")[1].split("###")[0]
    rows = {}
    for measure in ["Distance (m)", "Rotation (rad)", "Minimum S_M", "Mean S_M"]:
        cells = [c.strip() for c in re.search(rf"\| {re.escape(measure)} \|(.*)\|", text).group(1).split("|")]
        rows[measure] = [float(cells[0]), float(cells[2]), float(cells[4])]
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=".", help="directory for duty_factor_sweep.png")
    ap.add_argument("--check", help="docs/results.md: exit 1 unless Table 4.3's row is reproduced")
    ap.add_argument("--points", type=int, default=6, help="yaw rates in the sweep (besides Table 4.3's)")
    args = ap.parse_args()
    robot = hexplorer.load_robot_model(hexplorer.default_model_path)
    brain = hexplorer.GaitModels(robot).brain
    beta_of = lambda wy: brain.u_max / (abs(wy) * brain.r_max + brain.u_max)  # eq. 3.12

    yaw_rates = sorted(set(np.round(np.linspace(0.03, 0.15, args.points), 4)) | {TABLE_WY})
    rotation = {m: [] for m in MARGINS}
    table = None
    print(f"{'ω_y [rad/s]':>12} {'β':>6}  " + "  ".join(f"{m + ' rot [rad]':>18}" for m in MARGINS))
    for wy in yaw_rates:
        reports = [five_cycles(robot, wy, m) for m in MARGINS]
        for m, r in zip(MARGINS, reports):
            rotation[m].append(r["rotation_rad"])
        print(f"{wy:12.3f} {beta_of(wy):6.3f}  " + "  ".join(f"{r['rotation_rad']:18.3f}" for r in reports))
        if wy == TABLE_WY:
            table = reports

    print(f"\nTable 4.3: 5 gait cycles in pure rotation, ω_y = {TABLE_WY} rad/s (β = {beta_of(TABLE_WY):.3f})")
    measures = {"Distance (m)": "distance_m", "Rotation (rad)": "rotation_rad",
                "Minimum S_M": "min_stability_margin", "Mean S_M": "mean_stability_margin"}
    print(f"{'measure':<16}" + "".join(f"{m:>12}" for m in MARGINS))
    for name, key in measures.items():
        print(f"{name:<16}" + "".join(f"{r[key]:12.3f}" for r in table))

    betas = [beta_of(w) for w in yaw_rates]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for m in MARGINS:
        ax.plot(betas, rotation[m], "o-", label=f"{m} margin")
    ax.axvline(beta_of(TABLE_WY), color="grey", ls=":", label="Table 4.3 (ω_y = 0.15 rad/s)")
    ax.set_xlabel("duty factor β (eq. 3.12)")
    ax.set_ylabel("rotation in 5 gait cycles [rad]")
    ax.set_title("Pure rotation: rotation per 5 cycles against β (kinematic simulation)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    fig.savefig(os.path.join(args.out, "duty_factor_sweep.png"), dpi=110)

    if args.check:
        want = table_4_3_from(args.check)
        for name, key in measures.items():
            got = [round(r[key], 3) for r in table]
            if got != want[name]:
                print(f"duty_factor_sweep: {name} {got} differs from {args.check}'s {want[name]}", file=sys.stderr)
                return 1
        print(f"Table 4.3's row matches {args.check}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
