"""Long calls release the GIL: a Python thread keeps running while a simulation runs.

Two threads faster than one would need two free cores, which a shared CI machine does not
promise; instead this counts the work a pure-Python thread gets done during a run. With the
GIL held it could not run at all (zero iterations); released, it runs for most of the call,
whatever the load. The speed-up on free cores is measured in python/bench/ (docs/python.md).
"""
import threading
import time

import numpy as np

import hexplorer


def python_progress_during(call):
    stop = threading.Event()
    count = [0]

    def spin():
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    time.sleep(0.05)  # the spinner is running
    before = count[0]
    t0 = time.perf_counter()
    call()
    elapsed = time.perf_counter() - t0
    during = count[0] - before
    stop.set()
    t.join()
    return during, elapsed


def test_a_simulation_run_releases_the_gil(model):
    backend = "bullet" if "bullet" in hexplorer.parts else "plant"
    sim = hexplorer.Simulation(model, backend)
    during, elapsed = python_progress_during(lambda: sim.run(4.0, hexplorer.BodyInputs(vx=0.02)))
    assert elapsed > 0.05  # long enough to tell (measured 0.3-1 s)
    # Held, the spinner gets ~one switch interval (5 ms) of the whole call at most.
    assert during > 1000


def test_forward_kinematics_releases_the_gil(model):
    g = model.legs[0].geometry
    q = np.tile([g.L1_min + 0.01, g.L2_min + 0.01, 0.0], (1_000_000, 1))
    during, elapsed = python_progress_during(lambda: hexplorer.forward_kinematics(g, q))
    assert elapsed > 0.05  # ≈ 0.13 s of CPU
    assert during > 1000
