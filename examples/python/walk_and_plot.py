"""Walks the robot on the Bullet physics simulation and plots its gait diagram and
stability margin S_M with matplotlib.

The robot is homed on a stand, lowered onto its feet, and walks a schedule: forward at
2 cm/s, then crab at 45°, then a turn. From the telemetry (numpy columns, named as
hexplorer-sim's CSV) the script draws each leg's support phases (a bar while the foot is
in support; the wave gait's touch-downs run from the hind to the front legs, §3.1.4) and
S_M (gait/stability_margin.hpp; 0.5 is a tripod on its nominal footholds, below 0 the
robot would tip). Writes walk.png (and, with --snapshot, a rendered frame).

    python walk_and_plot.py [--out DIR] [--duration S] [--backend bullet|plant|kinematic]
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hexplorer  # noqa: E402

# t [s], vx [m/s], vz [m/s], wy [rad/s]: piecewise constant from each row's t
SCHEDULE = np.array([
    [0.0, 0.02, 0.0, 0.0],
    [8.0, 0.014, 0.014, 0.0],
    [14.0, 0.0, 0.0, 0.1],
])


def support_intervals(t, support):
    """(start, length) of each run of support rows."""
    s = np.concatenate([[0], support.astype(int), [0]])
    edges = np.flatnonzero(np.diff(s))
    starts, ends = edges[::2], edges[1::2] - 1
    dt = np.median(np.diff(t)) if len(t) > 1 else 0.01
    return [(t[a], t[b] - t[a] + dt) for a, b in zip(starts, ends)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=".", help="directory for walk.png")
    ap.add_argument("--duration", type=float, default=20.0, help="walk time [s]")
    backends = hexplorer.backends
    ap.add_argument("--backend", default="bullet" if "bullet" in backends else "plant", choices=backends)
    ap.add_argument("--snapshot", action="store_true", help="also render the last frame to walk_frame.png")
    args = ap.parse_args()

    robot = hexplorer.load_robot_model(hexplorer.default_model_path)
    sim = hexplorer.Simulation(robot, args.backend, seed=1)
    sim.run(args.duration, SCHEDULE)
    tel = sim.telemetry()
    report = sim.report()
    walk = tel["t"] >= 0.0  # the rows before t = 0 are the bring-up (homing, standing)
    t = tel["t"][walk]

    fig, (gait, sm) = plt.subplots(2, 1, figsize=(10, 6), sharex=True,
                                   gridspec_kw={"height_ratios": [1.3, 1]})
    for leg in range(1, 7):
        bars = support_intervals(t, tel[f"leg{leg}_support"][walk] > 0.5)
        gait.broken_barh(bars, (leg - 0.4, 0.8), color="tab:blue")
    gait.set_yticks(range(1, 7), [f"leg {i}" for i in range(1, 7)])
    gait.set_ylim(6.6, 0.4)
    gait.set_title(f"{args.backend} backend: gait diagram (bars: support) and stability margin")
    for t0 in SCHEDULE[1:, 0]:
        for ax in (gait, sm):
            ax.axvline(t0, color="grey", ls=":", lw=1)
    sm.plot(t, tel["stability_margin"][walk], color="tab:green", lw=1)
    sm.axhline(0.5, color="grey", lw=0.8, ls="--")
    sm.set_ylabel("S_M")
    sm.set_xlabel("t [s]")
    sm.grid(alpha=0.3)
    fig.text(0.01, 0.01, f"distance {report['distance_m']:.3f} m, rotation {report['rotation_rad']:.3f} rad, "
             f"S_M over the contact switches min {report['min_stability_margin']:.3f} mean "
             f"{report['mean_stability_margin']:.3f}, on the grounded feet min "
             f"{report['min_ground_stability_margin']:.3f}"
             + ("   FELL" if report["fell"] else ""), fontsize=9)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    os.makedirs(args.out, exist_ok=True)
    fig.savefig(os.path.join(args.out, "walk.png"), dpi=110)
    print(f"{args.backend}: {t[-1]:.1f} s, distance {report['distance_m']:.3f} m, rotation "
          f"{report['rotation_rad']:.3f} rad, S_M min {report['min_ground_stability_margin']:.3f} on the grounded "
          f"feet ({report['min_stability_margin']:.3f} over the contact switches), fell {report['fell']}")
    if args.snapshot and "render" in hexplorer.parts:
        plt.imsave(os.path.join(args.out, "walk_frame.png"), sim.snapshot(width=640, height=360))
    # the walk must walk: forward most of the way, the centre of mass inside the polygon of
    # the feet the ground carries (the campaigns' rule; a contact switch opens below a tenth
    # of the weight, so the switches' margin dips at every hand-over: docs/campaigns.md)
    ok = report["distance_m"] > 0.1 and not report["fell"] and report["min_ground_stability_margin"] > 0
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
