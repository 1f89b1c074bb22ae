"""The wave gait from Python: Table 3.2, eq. 3.12, and a gait scripted tick by tick."""
import numpy as np
import pytest

import hexplorer

# Table 3.2 of the thesis, transcribed from its text: ψ_i × 4 at β = 1/2 and × 6 at β = 2/3,
# rows α = π/6, 3π/6, ..., 11π/6, columns legs 1..6.
TABLE_HALF = [[1, 3, 1, 3, 1, 3]] * 6  # eq. 3.15: every row the same
TABLE_TWO_THIRDS = [
    [0, 3, 1, 5, 2, 4],
    [1, 3, 0, 4, 2, 5],
    [2, 4, 0, 3, 1, 5],
    [2, 5, 1, 3, 0, 4],
    [1, 5, 2, 4, 0, 3],
    [0, 4, 2, 5, 1, 3],
]
ALPHA = np.array([(2 * i - 1) * np.pi / 6 for i in range(1, 7)])


def circular_distance(a, b):
    d = np.abs(a - b) % 1.0
    return np.minimum(d, 1.0 - d)


@pytest.mark.parametrize("beta, table, denominator", [(0.5, TABLE_HALF, 4), (2.0 / 3.0, TABLE_TWO_THIRDS, 6)])
def test_all_72_entries_of_table_3_2_to_the_rounding_of_alpha(beta, table, denominator):
    psi = hexplorer.relative_phases(ALPHA, np.array([beta]))
    want = np.array(table) / denominator
    # α = (2i−1)π/6 and β = 2/3 are themselves rounded doubles: ψ is off by a few ulps of 1
    # at most (measured 1.3e-15 = 6 eps), on the circle (a 0 may come out as 1 − 1e-16).
    assert np.max(circular_distance(psi, want)) <= 8 * np.finfo(float).eps
    assert np.all((psi >= 0) & (psi < 1))


def test_scalar_relative_phase_agrees_with_the_array_form():
    rng = np.random.default_rng(5)
    alpha = rng.uniform(-10, 10, 300)
    beta = rng.uniform(0.5, 1.0, 300)
    psi = np.vstack([hexplorer.relative_phases(alpha[k:k + 1], beta[k:k + 1]) for k in range(300)])
    one = np.array([[hexplorer.relative_phase(a, b, i) for i in range(1, 7)] for a, b in zip(alpha, beta)])
    assert np.array_equal(psi, one)


def test_duty_factor_is_eq_3_12():
    rng = np.random.default_rng(7)
    vx, vz, wy = rng.uniform(-0.1, 0.1, (3, 1000))
    r_max, u_max = 0.33, 0.05
    beta = hexplorer.duty_factor(vx, vz, wy, r_max, u_max)
    assert np.allclose(beta, u_max / (np.hypot(vx, vz) + np.abs(wy) * r_max + u_max), rtol=1e-15, atol=0)
    with pytest.raises(ValueError, match="u_max > 0"):
        hexplorer.duty_factor(vx, vz, wy, r_max, 0.0)


def test_gait_config_names_bad_methods():
    c = hexplorer.GaitConfig()
    c.margin = "quadratic"
    assert c.margin == "quadratic"
    with pytest.raises(hexplorer.Error, match="first, quadratic or exact"):
        c.margin = "linear"


def scripted_walk(model, command, seconds, control_hz=100):
    """The brain and six leg gaits stepped tick by tick, with ideal joints: support feet move
    at the commanded foot velocity, transfer feet are where their trajectory says."""
    models = hexplorer.GaitModels(model)
    brain = hexplorer.Brain(models)
    feet = [np.array([l.centre[0], l.y_support, l.centre[1]]) for l in models.legs]
    legs = [hexplorer.LegGait(models, i + 1, feet[i]) for i in range(6)]
    dt = 1.0 / control_hz
    per_tick = round(models.brain.dt * control_hz)
    phis, supports, betas = [], [], []
    for tick in range(round(seconds / models.brain.dt)):
        b = brain.step(command)
        out = [leg.step(b, feet[i], True) for i, leg in enumerate(legs)]
        brain.collect([o[0] for o in out])
        phis.append(brain.phi)
        betas.append(b.beta)
        supports.append([leg.support for leg in legs])
        for k in range(per_tick):
            for i, leg in enumerate(legs):
                c = leg.motion_command(feet[i], k * dt, False)
                feet[i] = feet[i] + c["v_foot"] * dt if c["support"] else c["p_target"]
    return np.array(phis), np.array(supports), np.array(betas)


def test_a_scripted_forward_walk_advances_the_phase_with_a_wave_gait(model):
    phis, supports, betas = scripted_walk(model, hexplorer.BodyInputs(vx=0.02), 20.0)
    assert np.all(np.diff(phis) >= 0)
    assert phis[-1] - phis[0] > 1.0  # more than a gait cycle in 20 s at 2 cm/s
    # β ≥ ½ keeps at least three feet down at every broadcast (§3.1.1)
    assert supports.sum(axis=1).min() >= 3
    # every leg both supported and transferred
    assert np.all(supports.any(axis=0)) and np.all((~supports).any(axis=0))
    assert 0.5 <= betas.min() and betas.max() <= 1.0
