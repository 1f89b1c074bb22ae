"""The robot model from Python: the shipped description, its numbers, views, errors."""
import os
import re

import numpy as np
import pytest

import hexplorer


def test_shipped_model_has_six_legs_with_the_thesis_geometry(model):
    assert len(model.legs) == 6
    assert [leg.number for leg in model.legs] == [1, 2, 3, 4, 5, 6]
    g = model.legs[0].geometry
    # models/hexplorer.urdf <leg_defaults><rpr>: the numbers of the description file
    assert (g.R1, g.R2, g.R5) == (0.222, 0.276, 0.183)
    assert g.ranges["L1"][0] < g.ranges["L1"][1]
    assert set(g.lengths) == {"R1", "R2", "R3", "R4", "R5", "R6", "R7"}


def test_masses_add_up_to_the_total(model):
    legs = sum(leg.mass for leg in model.legs)
    assert model.total_mass == pytest.approx(model.body.mass + legs, rel=1e-12)
    assert model.body.inertia.shape == (3, 3)
    assert model.body.com.shape == (3,)


def test_arrays_are_read_only_views(model):
    com = model.body.com
    with pytest.raises(ValueError):
        com[0] = 1.0


def test_a_bad_description_raises_with_file_and_line(tmp_path):
    text = open(hexplorer.default_model_path).read()
    bad = text.replace('R2="0.276"', 'R2="-0.1"', 1)
    assert bad != text
    path = tmp_path / "bad.urdf"
    path.write_text(bad)
    line = next(i for i, l in enumerate(bad.splitlines(), 1) if 'R2="-0.1"' in l)
    with pytest.raises(hexplorer.Error) as e:
        hexplorer.load_robot_model(str(path))
    assert re.match(rf"{re.escape(str(path))}:{line}: .*R2", str(e.value)), str(e.value)
    assert isinstance(e.value, ValueError)


def test_a_missing_file_raises_naming_it(tmp_path):
    with pytest.raises(hexplorer.Error, match="nowhere.urdf"):
        hexplorer.load_robot_model(str(tmp_path / "nowhere.urdf"))


def test_write_then_load_gives_the_same_numbers(model, tmp_path):
    out = tmp_path / "copy.urdf"
    xml = hexplorer.write_robot_model(model, hexplorer.default_model_path, str(out))
    assert out.read_text() == xml
    again = hexplorer.load_robot_model(str(out))
    for a, b in zip(model.legs, again.legs):
        assert a.geometry.lengths == b.geometry.lengths
        assert a.geometry.ranges == b.geometry.ranges


def test_leg_numbers_outside_1_to_6_raise(model):
    with pytest.raises(IndexError, match="1..6"):
        model.leg(7)
    assert model.leg(3).number == 3
