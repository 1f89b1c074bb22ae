"""Simulations from Python against hexplorer-sim: the same options give the same telemetry
(byte for byte as CSV, and as numpy columns to the CSV's printed precision) and report."""
import json
import subprocess

import numpy as np
import pytest

import hexplorer
from conftest import app

needs_bullet = pytest.mark.skipif("bullet" not in hexplorer.parts, reason="this build has no bullet part")


def run_app(tmp_path, *args, status=0):
    """hexplorer-sim's telemetry and report; `status` its exit status (1: the run halted)."""
    csv, report = tmp_path / "t.csv", tmp_path / "r.json"
    done = subprocess.run([app("HEXPLORER_SIM_APP"), "--model", hexplorer.default_model_path, "--quiet",
                           "--telemetry", str(csv), "--report", str(report), *args])
    assert done.returncode == status
    return csv.read_text(), json.loads(report.read_text())


def assert_same_run(sim, csv, report):
    assert sim.telemetry_csv() == csv
    assert sim.report() == report
    # The columns are the rows' doubles; the CSV prints each with fixed decimals.
    header, *rows = csv.splitlines()
    names = header.split(",")
    table = np.array([[float(x) for x in r.split(",")] for r in rows])
    cols = sim.telemetry()
    assert list(cols) == names
    for j, name in enumerate(names):
        decimals = max((len(r.split(",")[j].partition(".")[2]) for r in rows[:50]), default=0)
        assert np.max(np.abs(cols[name] - table[:, j])) <= 0.5 * 10.0 ** -decimals * (1 + 1e-9), name


@pytest.mark.parametrize("backend, args", [
    ("kinematic", dict(vx=0.03, wy=0.05)),
    ("plant", dict(vx=0.02, seed=7)),
])
def test_node_free_and_plant_backends_equal_hexplorer_sim(model, tmp_path, backend, args):
    seed = args.pop("seed", None)
    opts = {} if seed is None else {"seed": seed}
    csv, report = run_app(tmp_path, "--backend", backend, "--duration", "3",
                          *[f"--{k}={v}" for k, v in args.items()], *([f"--seed={seed}"] if seed else []))
    sim = hexplorer.Simulation(model, backend, **opts)
    sim.run(3.0, hexplorer.BodyInputs(**args))
    assert_same_run(sim, csv, report)


@needs_bullet
def test_a_bullet_run_with_a_schedule_a_fault_and_options_equals_hexplorer_sim(model, tmp_path):
    commands = tmp_path / "commands.csv"
    commands.write_text("t,vx,vz,wy\n0,0.02,0,0\n1.5,0,0.02,0.1\n")
    csv, report = run_app(tmp_path, "--backend", "bullet", "--duration", "4", "--commands", str(commands),
                          "--seed", "3", "--margin", "quadratic", "--telemetry-rate", "20",
                          "--inject-fault", "2.5:2:estop", "--after-halt", "0.3", status=1)
    sim = hexplorer.Simulation(model, "bullet", seed=3, margin="quadratic", telemetry_rate=20,
                               inject_fault="2.5:2:estop", after_halt=0.3)
    sim.run(4.0, str(commands))
    assert_same_run(sim, csv, report)
    assert sim.halted and report["halted"] and report["injected_faults"][0]["leg"] == 2


def test_a_kinematic_run_on_five_legs_has_hexplorer_sims_legs_active_columns(model, tmp_path):
    # A hip encoder dead at 1 s: the kinematic backend parks leg 2 (toward the five-leg
    # gait); its telemetry has the legs_active and parked_leg columns (sim/telemetry.hpp).
    csv, report = run_app(tmp_path, "--backend", "kinematic", "--duration", "6", "--vx", "0.01",
                          "--inject-fault", "1:2:hip-encoder")
    sim = hexplorer.Simulation(model, "kinematic", inject_fault="1:2:hip-encoder")
    sim.run(6.0, hexplorer.BodyInputs(vx=0.01))
    assert_same_run(sim, csv, report)
    cols = sim.telemetry()
    assert cols["parked_leg"][0] == 0 and cols["parked_leg"][-1] == 2


def test_a_plant_world_and_a_standing_start_equal_hexplorer_sim(model, tmp_path):
    csv, report = run_app(tmp_path, "--backend", "plant", "--duration", "3", "--vx", "0.01", "--start", "standing",
                          "--drive-spread", "0.5", "--sensor-noise", "0.2:5", "--seed", "4")
    sim = hexplorer.Simulation(model, "plant", start="standing", drive_spread=0.5, sensor_noise="0.2:5", seed=4)
    sim.run(3.0, hexplorer.BodyInputs(vx=0.01))
    assert_same_run(sim, csv, report)
    assert report["world"]["drive_spread"] == 0.5


@needs_bullet
def test_a_bullet_world_equals_hexplorer_sim(model, tmp_path):
    csv, report = run_app(tmp_path, "--backend", "bullet", "--duration", "3", "--vx", "0.01", "--start", "standing",
                          "--friction", "0.5", "--mass-scale", "1.1", "--payload", "1.5:0.02:-0.03", "--gravity", "9.7")
    sim = hexplorer.Simulation(model, "bullet", start="standing", friction=0.5, mass_scale=1.1,
                               payload="1.5:0.02:-0.03", gravity=9.7)
    sim.run(3.0, hexplorer.BodyInputs(vx=0.01))
    assert_same_run(sim, csv, report)
    assert report["world"]["friction"] == 0.5 and report["world"]["gravity"] == 9.7


def test_a_world_the_backend_cannot_honour_raises_naming_the_option(model):
    with pytest.raises(hexplorer.Error, match="friction"):
        hexplorer.Simulation(model, "plant", friction=0.5)
    with pytest.raises(hexplorer.Error, match="friction"):
        hexplorer.Simulation(model, "bullet", friction=2.0)


def test_cycles_and_homing_options_equal_hexplorer_sim(model, tmp_path):
    csv, report = run_app(tmp_path, "--backend", "plant", "--cycles", "2", "--vx", "0.02", "--no-homing-telemetry",
                          "--foothold", "circle", "--cwv-scale", "0.9", "--u-max", "0.03")
    sim = hexplorer.Simulation(model, "plant", no_homing_telemetry=True, foothold="circle", cwv_scale=0.9,
                               u_max=0.03)
    sim.run(cycles=2, commands=hexplorer.BodyInputs(vx=0.02))
    assert_same_run(sim, csv, report)
    assert report["cycles"] >= 2


def test_commands_as_an_array_equal_the_csv_file(model, tmp_path):
    rows = np.array([[0, 0.02, 0, 0], [1.0, 0, 0.02, 0.1]])
    path = tmp_path / "c.csv"
    path.write_text("t,vx,vz,wy\n" + "".join(",".join(repr(float(x)) for x in r) + "\n" for r in rows))
    a, b = hexplorer.Simulation(model, "kinematic"), hexplorer.Simulation(model, "kinematic")
    a.run(2.0, rows)
    b.run(2.0, str(path))
    assert a.telemetry_csv() == b.telemetry_csv()


def test_stepping_tick_by_tick_equals_run(model):
    a, b = hexplorer.Simulation(model, "kinematic"), hexplorer.Simulation(model, "kinematic")
    a.run(1.0, hexplorer.BodyInputs(vx=0.02))
    cmd = hexplorer.BodyInputs(vx=0.02)
    while b.time + 1e-9 < 1.0:
        b.step(cmd)
    assert a.telemetry_csv() == b.telemetry_csv()


def test_bad_options_raise_naming_the_option(model):
    with pytest.raises(hexplorer.Error, match="unknown option 'speed'.*inject_fault"):
        hexplorer.Simulation(model, "kinematic", speed=1)
    with pytest.raises(hexplorer.Error, match=r"option u_max: wants a finite number in \[0.001, 0.2\] m/s"):
        hexplorer.Simulation(model, "plant", u_max=1.0)
    with pytest.raises(hexplorer.Error, match="option inject_fault: .*leg"):
        hexplorer.Simulation(model, "plant", inject_fault="1:9:estop")
    with pytest.raises(hexplorer.Error, match="unknown backend 'mujoco'"):
        hexplorer.Simulation(model, "mujoco")
    with pytest.raises(hexplorer.Error, match="telemetry_rate: wants a divisor"):
        hexplorer.Simulation(model, "kinematic", telemetry_rate=30)


def test_a_bad_commands_file_raises_with_its_line(model, tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("t,vx,vz,wy\n0,0.02,0,0\n1,abc,0,0\n")
    with pytest.raises(hexplorer.Error, match=rf"{path}:3"):
        hexplorer.Simulation(model, "kinematic").run(2.0, str(path))


def test_columns_are_numpy_views_of_the_rows(model):
    sim = hexplorer.Simulation(model, "kinematic")
    sim.run(1.0, hexplorer.BodyInputs(vx=0.02))
    cols = sim.telemetry()
    assert cols["t"].dtype == np.float64 and cols["t"].shape == (sim.rows,)
    assert cols["t"].flags.owndata is False  # held by the capsule of the vector it was built in


@pytest.mark.skipif("render" not in hexplorer.parts, reason="this build has no render part")
def test_snapshot_and_video(model, tmp_path):
    sim = hexplorer.Simulation(model, "kinematic")
    sim.run(1.0, hexplorer.BodyInputs(vx=0.02))
    img = sim.snapshot(0.5, 160, 120)
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    assert img.std() > 5  # a scene, not a blank frame
    sim.write_video(str(tmp_path / "walk.mp4"), fps=10, width=160, height=120)
    assert (tmp_path / "walk.mp4").stat().st_size > 1000
    with pytest.raises(hexplorer.Error, match="even width"):
        sim.write_video(str(tmp_path / "odd.mp4"), width=161, height=120)
