"""Shared fixtures: the shipped model and the C++ programs the tests compare against."""
import os

import pytest

import hexplorer


@pytest.fixture(scope="session")
def model():
    return hexplorer.load_robot_model(hexplorer.default_model_path)


def app(var):
    path = os.environ.get(var)
    if not path or not os.path.exists(path):
        pytest.fail(f"{var} is not set to a built program (run through ctest)")
    return path
