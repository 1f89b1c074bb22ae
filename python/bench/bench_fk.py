"""Forward kinematics from Python: 10⁶ poses in one call against the C++ loop
(hexplorer-bench's BM_ForwardKinematicsBatch1M, the same poses and loop), the cost of one
call with one pose, and the same poses split over two threads (the GIL is released).
Target: ≤ 1.5× the C++ loop (docs/python.md has the numbers).

    python bench_fk.py [--bench build/bench/hexplorer-bench] [--repeat 5]
"""
import argparse
import json
import subprocess
import sys
import threading
import time

import numpy as np

import hexplorer

N = 1_000_000


def poses(g):
    """The low-discrepancy sequence of bench/bench_fk_batch.cpp over the joint box."""
    k = np.arange(N, dtype=float)
    frac = lambda x: x - np.floor(x)
    return np.column_stack([
        g.L1_min + (g.L1_max - g.L1_min) * frac(k * 0.6180339887498949),
        g.L2_min + (g.L2_max - g.L2_min) * frac(k * 0.7548776662466927),
        g.theta3_min + (g.theta3_max - g.theta3_min) * frac(k * 0.5698402909980532),
    ])


def best_of(repeat, f, clock=time.perf_counter):
    times = []
    for _ in range(repeat):
        t0 = clock()
        f()
        times.append(clock() - t0)
    return min(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", help="hexplorer-bench, for the C++ loop's time")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    g = hexplorer.load_robot_model(hexplorer.default_model_path).legs[0].geometry
    q = poses(g)
    py = best_of(args.repeat, lambda: hexplorer.forward_kinematics(g, q))
    # CPU time of this thread: on a loaded machine it says more than the wall clock.
    py_cpu = best_of(args.repeat, lambda: hexplorer.forward_kinematics(g, q), time.thread_time)
    print(f"python: forward_kinematics over {N} poses: {py * 1e3:.1f} ms ({py / N * 1e9:.1f} ns a pose), "
          f"CPU {py_cpu * 1e3:.1f} ms")
    one = q[0].copy()
    calls = 100_000
    single = best_of(args.repeat, lambda: [hexplorer.forward_kinematics(g, one) for _ in range(calls)]) / calls
    print(f"python: one call with one pose: {single * 1e9:.0f} ns")
    # The GIL is released in the loop: two threads on two free cores take about the time of one.
    halves = [q[: N // 2], q[N // 2:]]

    def two_threads():
        ts = [threading.Thread(target=hexplorer.forward_kinematics, args=(g, h)) for h in halves]
        for t in ts:
            t.start()
        for t in ts:
            t.join()

    two = best_of(args.repeat, two_threads)
    print(f"python: the same poses in two threads: {two * 1e3:.1f} ms (speed-up {py / two:.2f} on "
          f"{len(__import__('os').sched_getaffinity(0))} cores)")
    if args.bench:
        out = subprocess.run([args.bench, "--benchmark_filter=BM_ForwardKinematicsBatch1M|BM_ForwardKinematicsCold$",
                              f"--benchmark_repetitions={args.repeat}", "--benchmark_format=json"],
                             check=True, capture_output=True, text=True).stdout
        runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
        batch = [b for b in runs if b["name"].startswith("BM_ForwardKinematicsBatch1M")]
        cpp = min(b["real_time"] for b in batch) / 1e3
        cpp_cpu = min(b["cpu_time"] for b in batch) / 1e3
        cold = min(b["real_time"] for b in runs if b["name"] == "BM_ForwardKinematicsCold")
        print(f"c++:    the same loop: {cpp * 1e3:.1f} ms ({cpp / N * 1e9:.1f} ns a pose), CPU {cpp_cpu * 1e3:.1f} ms; "
              f"one cold FK {cold:.0f} ns")
        print(f"ratio python / c++ over 10^6 poses: wall {py / cpp:.3f}, CPU {py_cpu / cpp_cpu:.3f} (target <= 1.5)")
        print(f"binding overhead of one call: {single * 1e9 - cold:.0f} ns")
        return 0 if py_cpu / cpp_cpu <= 1.5 else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
