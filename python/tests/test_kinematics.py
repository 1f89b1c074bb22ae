"""Kinematics from Python against the C++ library, bit for bit (kinematics_dump)."""
import subprocess

import numpy as np
import pytest

import hexplorer
from conftest import app

N = 400  # poses per leg


@pytest.fixture(scope="module")
def dump():
    out = subprocess.run([app("HEXPLORER_KINEMATICS_DUMP"), hexplorer.default_model_path, str(N)],
                         check=True, capture_output=True, text=True).stdout
    rows = [line.split() for line in out.splitlines()]
    assert len(rows) == 6 * N
    num = lambda s: float.fromhex(s)
    return {
        "leg": np.array([int(r[0]) for r in rows]),
        "q": np.array([[num(x) for x in r[1:4]] for r in rows]),
        "ok": np.array([r[4] == "1" for r in rows]),
        "foot": np.array([[num(x) for x in r[5:8]] for r in rows]),
        "ik_status": np.array([int(r[8]) for r in rows]),
        "ik_q": np.array([[num(x) for x in r[9:12]] for r in rows]),
        "jv_status": np.array([int(r[12]) for r in rows]),
        "jv": np.array([[num(x) for x in r[13:16]] for r in rows]),
    }


def same_bits(a, b):
    """Equal as IEEE doubles, NaN where NaN."""
    return np.array_equal(a.view(np.uint64), b.view(np.uint64)) or np.array_equal(a, b, equal_nan=True) and \
        np.array_equal(np.signbit(a), np.signbit(b))


@pytest.mark.parametrize("leg", range(1, 7))
def test_forward_kinematics_equals_cpp_bit_for_bit(model, dump, leg):
    sel = dump["leg"] == leg
    g = model.leg(leg).geometry
    foot, ok = hexplorer.forward_kinematics(g, dump["q"][sel])
    assert np.array_equal(ok, dump["ok"][sel])
    assert 0 < ok.sum() < ok.size  # the grid reaches beyond the joint box: both outcomes occur
    assert same_bits(foot, dump["foot"][sel])


@pytest.mark.parametrize("leg", range(1, 7))
def test_inverse_kinematics_equals_cpp_bit_for_bit(model, dump, leg):
    sel = dump["leg"] == leg
    g = model.leg(leg).geometry
    q, status = hexplorer.inverse_kinematics(g, dump["foot"][sel])
    assert np.array_equal(status, dump["ik_status"][sel])
    assert same_bits(q, dump["ik_q"][sel])


@pytest.mark.parametrize("leg", range(1, 7))
def test_joint_velocities_equal_cpp_bit_for_bit(model, dump, leg):
    sel = dump["leg"] == leg
    g = model.leg(leg).geometry
    v = np.tile([0.01, -0.02, 0.005], (sel.sum(), 1))
    qd, status = hexplorer.joint_velocities(g, dump["q"][sel], v)
    assert np.array_equal(status, dump["jv_status"][sel])
    assert same_bits(qd, dump["jv"][sel])


def test_ik_inverts_fk_inside_the_box(model):
    g = model.legs[0].geometry
    rng = np.random.default_rng(3)
    lo = np.array([g.L1_min, g.L2_min, g.theta3_min])
    hi = np.array([g.L1_max, g.L2_max, g.theta3_max])
    q = lo + (hi - lo) * rng.random((2000, 3))
    foot, ok = hexplorer.forward_kinematics(g, q)
    back, status = hexplorer.inverse_kinematics(g, foot[ok])
    assert np.all(status == hexplorer.IkStatus.OK)
    assert np.max(np.abs(back - q[ok])) < 1e-8  # FK's 1e-10 m residual through the Jacobian's gain


def test_one_pose_gives_scalars(model):
    g = model.legs[0].geometry
    foot, ok = hexplorer.forward_kinematics(g, np.array([g.L1_min, g.L2_min, 0.0]))
    assert foot.shape == (3,) and ok is True


def test_warm_start_converges_along_a_trajectory(model):
    g = model.legs[0].geometry
    s = np.linspace(0, 1, 500)[:, None]
    q = np.hstack([g.L1_min + (g.L1_max - g.L1_min) * s, g.L2_min + (g.L2_max - g.L2_min) * s * 0.5,
                   np.zeros_like(s)])
    cold, ok_c = hexplorer.forward_kinematics(g, q)
    warm, ok_w, it, res = hexplorer.forward_kinematics(g, q, warm_start=True, info=True)
    assert ok_c.all() and ok_w.all()
    assert np.max(np.abs(cold - warm)) < 1e-9
    assert it[2:].max() <= 2 and np.all(res <= 1e-10)


def test_bad_shapes_raise_naming_the_argument(model):
    with pytest.raises(ValueError, match=r"q \(L1, L2, theta3\).*\(N, 3\)"):
        hexplorer.forward_kinematics(model.legs[0].geometry, np.zeros((4, 2)))


def test_workspace_slices_and_distances(model):
    g = model.legs[0].geometry
    vw = hexplorer.vertical_workspace(g)
    assert vw.w_min < -0.245 < vw.w_max
    ws = hexplorer.horizontal_workspace(g, -0.245)
    c = ws.centre()
    assert ws.contains(c)
    assert ws.signed_distance(c) < 0
    # the inscribed circle's radius is the centre's distance to the boundary
    centre, radius = ws.inscribed_circle()
    assert -ws.signed_distance(centre) == pytest.approx(radius, abs=1e-9)
    d, kind = ws.ray_distance(np.array([c, c]), np.array([[1.0, 0.0], [0.0, 1.0]]))
    assert np.all(kind == 0) and np.all(d >= radius - 1e-12)
    t = hexplorer.workspace_slices(g, vw.w_min + 1e-6, vw.w_max - 1e-6, 50)
    assert t["y"].shape == (50,) and np.all(t["v_max"][t["status"] == 0] > t["v_min"][t["status"] == 0])
    poly = ws.polygon(0.95)
    assert poly.shape == (8, 2) and np.all(ws.contains(poly, 1e-12))
