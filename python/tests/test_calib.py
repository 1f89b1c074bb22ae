"""Calibration from Python: a geometry fit recovers a perturbed leg from its measured feet
(arrays and the log file give the same fit), the fitted model writes and reloads, and bad
logs raise with file:line."""
import numpy as np
import pytest

import hexplorer

pytestmark = pytest.mark.skipif("calib" not in hexplorer.parts, reason="this build has no calib part")

# The truth: the shipped legs with R3, R4, R5 moved by about a millimetre (every leg:
# <leg_defaults>; R1, R2, R6, R7 are repeated by the URDF's joint origins, so a text edit
# leaves them). The fit fits all seven.
NOMINAL = dict(R1=0.222, R2=0.276, R3=0.075, R4=0.157, R5=0.183, R6=0.053, R7=-0.109)
DELTA = dict(R1=0.0, R2=0.0, R3=0.0005, R4=-0.0011, R5=0.0007, R6=0.0, R7=0.0)
NOISE = 1e-4  # per-axis foot measurement σ [m]


@pytest.fixture(scope="module")
def truth():
    text = open(hexplorer.default_model_path).read()
    old = " ".join(f'{k}="{v:g}"' for k, v in NOMINAL.items())
    assert old in text
    new = " ".join(f'{k}="{NOMINAL[k] + DELTA[k]:.6g}"' for k in NOMINAL)
    return hexplorer.load_robot_model_from_string(text.replace(old, new), "truth.urdf")


def measured_feet(truth, leg, n, seed):
    g = truth.leg(leg).geometry
    rng = np.random.default_rng(seed)
    lo = np.array([g.L1_min, g.L2_min, g.theta3_min])
    hi = np.array([g.L1_max, g.L2_max, g.theta3_max])
    q = lo + (hi - lo) * rng.random((n, 3))
    foot, ok = hexplorer.forward_kinematics(g, q)
    q, foot = q[ok], foot[ok] + rng.normal(0.0, NOISE, (ok.sum(), 3))
    return {"leg": np.full(len(q), leg), "q": q, "foot": foot}


def test_geometry_fit_recovers_the_perturbed_lengths(model, truth, tmp_path):
    data = measured_feet(truth, 2, 3000, seed=11)
    fit = hexplorer.fit_geometry(model, data, legs=[2])
    leg = fit["legs"][0]
    assert leg["leg"] == 2 and leg["samples"] == len(data["q"])
    assert leg["held"] == []  # a full log of the joint box observes every parameter
    assert abs(leg["after"]["R4"] - NOMINAL["R4"]) > 10 * leg["sigma"]["R4"]  # the move is seen
    for k in NOMINAL:
        err = leg["after"][k] - (NOMINAL[k] + DELTA[k])
        assert abs(err) <= 4 * leg["sigma"][k] + 1e-9, (k, err, leg["sigma"][k])
    assert leg["rms_after"] < leg["rms_before"]
    assert leg["residual_after"].shape == (leg["samples"],)
    # the model that comes back carries the fitted numbers, and writes and reloads
    fitted = fit["model"].leg(2).geometry
    assert fitted.R1 == leg["after"]["R1"]
    out = tmp_path / "fitted.urdf"
    hexplorer.write_robot_model(fit["model"], hexplorer.default_model_path, str(out))
    again = hexplorer.load_robot_model(str(out)).leg(2).geometry
    assert again.lengths == fitted.lengths


def test_a_log_file_round_trips_and_fits_the_same(model, truth, tmp_path):
    data = measured_feet(truth, 1, 400, seed=12)
    path = tmp_path / "geometry.csv"
    hexplorer.write_geometry_log(data, str(path))
    back = hexplorer.read_geometry_log(str(path))
    assert np.array_equal(back["leg"], data["leg"])
    assert np.array_equal(back["q"], data["q"]) and np.array_equal(back["foot"], data["foot"])
    a = hexplorer.fit_geometry(model, data, legs=[1], hold_unobservable=True)["legs"][0]
    b = hexplorer.fit_geometry(model, str(path), legs=[1], hold_unobservable=True)["legs"][0]
    assert a["after"] == b["after"] and a["sigma"] == b["sigma"]


def test_a_bad_log_row_raises_with_file_and_line(tmp_path):
    path = tmp_path / "bad.csv"
    data = {"leg": np.array([1, 1]), "q": np.full((2, 3), 0.1), "foot": np.zeros((2, 3))}
    hexplorer.write_geometry_log(data, str(path))
    lines = path.read_text().splitlines()
    lines[2] = lines[2].replace(lines[2].split(",")[1], "x", 1)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(hexplorer.Error, match=rf"^{path}:3: "):
        hexplorer.read_geometry_log(str(path))


def test_too_few_samples_raise_with_the_reason(model, truth):
    with pytest.raises(hexplorer.Error, match="fit_geometry: "):
        hexplorer.fit_geometry(model, measured_feet(truth, 1, 10, seed=1), legs=[1])


def test_pwm_map_fit_equals_hexplorer_calibrate_to_its_run_to_run_spread(model, tmp_path):
    import re
    import subprocess

    from conftest import app

    log, yaml = tmp_path / "joint-run.csv", tmp_path / "ff.yaml"
    subprocess.run([app("HEXPLORER_SIM_APP"), "--record-log", str(log), "--log-kind", "joint-run", "--legs", "1",
                    "--joints", "L1", "--quiet"], check=True)
    subprocess.run([app("HEXPLORER_CALIBRATE_APP"), "pwm-map", str(log), "-o", str(yaml), "--no-plots", "-q",
                    "--model", hexplorer.default_model_path], check=True)
    # leg 1, L1: the knots [|duty|, |velocity|] of the forward then the reverse branch,
    # printed as shortest round-trip doubles
    block = yaml.read_text().split("  - leg: 1\n")[1].split("    L2:")[0]
    knots = [(float(a), float(b)) for a, b in re.findall(r"- \[([^,]+), ([^\]]+)\]", block)]
    (fit,) = hexplorer.fit_pwm_maps(model, str(log))
    assert (fit["leg"], fit["joint"]) == (1, "L1")
    mine = list(zip(fit["forward"]["duty"], fit["forward"]["speed"])) + \
        list(zip(fit["reverse"]["duty"], fit["reverse"]["speed"]))
    # The fit is the app's to the last bits but for Ceres's two threads: the app's own runs
    # differ run to run by up to 3e-16 relative (measured); 1e-14 leaves room and nothing more.
    assert np.allclose(np.array(mine), np.array(knots), rtol=1e-14, atol=0)
    assert fit["rms"] < fit["rms_nominal"]
    with pytest.raises(hexplorer.Error, match="method wants thesis or trace"):
        hexplorer.fit_pwm_maps(model, str(log), method="mean")


def test_pwm_map_fit_on_arrays_equals_the_fit_on_the_log(model, tmp_path):
    import subprocess

    from conftest import app

    log = tmp_path / "joint-run.csv"
    subprocess.run([app("HEXPLORER_SIM_APP"), "--record-log", str(log), "--log-kind", "joint-run", "--legs", "2",
                    "--joints", "theta3", "--quiet"], check=True)
    arrays = hexplorer.read_joint_run_log(model, str(log))
    (a,) = hexplorer.fit_pwm_maps(model, arrays)
    (b,) = hexplorer.fit_pwm_maps(model, str(log))
    assert (a["leg"], a["joint"]) == (2, "theta3")
    assert np.allclose(a["forward"]["speed"], b["forward"]["speed"], rtol=1e-14, atol=0)  # Ceres's threads
    bad = dict(arrays, count=arrays["count"].copy())
    bad["count"][len(bad["count"]) // 2] += 10**6  # an encoder glitch no drive can make
    with pytest.raises(hexplorer.Error, match=r"^<arrays>:\d+: .*encoder step"):
        hexplorer.fit_pwm_maps(model, bad)
