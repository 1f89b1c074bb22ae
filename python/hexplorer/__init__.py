"""Hexplorer hexapod controller library: Python bindings (nanobind).

The robot model and its description file, leg kinematics over arrays of poses (thesis
ch. 4), the wave gait (ch. 3), simulations of every backend, calibration fits and campaign
results. SI units (m, rad, s); frames as in the thesis (y up). `parts` lists the parts of
the library this build has. docs/python.md.
"""
import os as _os

from ._hexplorer import *  # noqa: F401,F403
from ._hexplorer import parts  # noqa: F401

#: The robot description shipped with the package (models/hexplorer.urdf).
default_model_path = _os.path.join(_os.path.dirname(__file__), "models", "hexplorer.urdf")

__version__ = "0.1.0"
