"""`import kinedyn` stays light: no plotting, symbolic or integration libraries at import time."""

import subprocess
import sys


def test_import_kinedyn_is_light():
    code = ("import sys, kinedyn; heavy = [m for m in ('matplotlib', 'sympy', 'plotly', 'scipy.integrate',"
            " 'rich', 'PIL') if m in sys.modules]; print(','.join(heavy))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"import kinedyn pulled in: {out.stdout.strip()}"


def test_public_api_is_explicit():
    import kinedyn

    for name in kinedyn.__all__:
        assert hasattr(kinedyn, name), name


def test_one_public_name_per_function():
    """fk, rnea and Robot.dof are the names; the old duplicates are gone (docs/conventions.md)."""
    import kinedyn as kd

    for old in ("forward_kinematics", "inverse_dynamics"):
        assert not hasattr(kd, old) and old not in kd.__all__
        assert not hasattr(kd.kinematics, old) and not hasattr(kd.dynamics, old)
    assert not hasattr(kd.rrr(), "n") and kd.rrr().dof == 3


def test_sub_packages_load_on_first_use():
    """`import kinedyn as kd; kd.viz.plot_arm(...)` works as written (docs/tutorial.md), without its own
    import line, and none of them is loaded by `import kinedyn` itself."""
    code = ("import sys, kinedyn as kd; names = ('kinedyn.viz', 'kinedyn.io', 'kinedyn.sizing'); "
            "before = [m for m in names if m in sys.modules]; "
            "print(before, callable(kd.viz.plot_arm), callable(kd.io.load_study), callable(kd.sizing.select_drives), "
            "kd.transforms.rpy_to_matrix([0, 0, 0]).shape)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[] True True True (3, 3)", out.stdout + out.stderr
