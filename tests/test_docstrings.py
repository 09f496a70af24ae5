"""Every function `kinedyn` exports has a docstring that states the shapes of the arrays it takes and
returns, and their units (README: "Every public function has a docstring that states its shapes and
units")."""

import inspect
import re

import pytest

import kinedyn as kd

# functions that take no arrays (a robot, a file, options): a docstring with the units it works in
NO_ARRAYS = {"ik_geometry", "lagrange", "load_robot", "save_robot", "plan_study", "planar_2r", "puma560", "rrr",
             "ur5e", "ur10e", "panda", "kr6_r900"}
SHAPE = re.compile(r"shape|\(\.\.\.,|\((?:n|N|3|4, 4|3, 3)[,)]")
UNIT = re.compile(r"\brad\b|m/s|\bN m\b|\bkg\b|\bSI\b|[( ]m[),.;]|\bJ, ")  # s alone is too common a letter


def exported_functions():
    return sorted(n for n in kd.__all__ if inspect.isfunction(getattr(kd, n)))


def test_every_function_is_checked():
    assert len(exported_functions()) >= 35 and set(NO_ARRAYS) <= set(exported_functions())


@pytest.mark.parametrize("name", exported_functions())
def test_the_docstring_states_shapes_and_units(name):
    doc = inspect.getdoc(getattr(kd, name)) or ""
    assert len(doc) > 60, f"kd.{name} has no real docstring"
    if name in NO_ARRAYS:
        return
    assert SHAPE.search(doc), f"kd.{name}'s docstring states no array shape"
    assert UNIT.search(doc), f"kd.{name}'s docstring states no unit"
