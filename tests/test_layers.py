"""The layers of docs/architecture.md, checked from the source: each package imports only the layers
below it (the command line and the report are users of the library, never the other way round)."""

from __future__ import annotations

import ast
from pathlib import Path

import kinedyn

SRC = Path(kinedyn.__file__).parent
BASE = {"errors", "_checks", "_batch", "_text", "transforms"}
NUMERICS = BASE | {"model", "kinematics", "dynamics", "trajectory"}
#: package -> the kinedyn packages it may import (docs/architecture.md, "The layers")
ALLOWED = {
    "errors": set(), "_checks": {"errors"}, "_batch": {"errors"}, "_text": set(), "transforms": {"errors"},
    "model": BASE, "kinematics": BASE | {"model"}, "dynamics": BASE | {"model", "kinematics"},
    "trajectory": BASE | {"model", "kinematics", "dynamics"},
    "symbolic": NUMERICS,
    "planning": NUMERICS,
    "io": NUMERICS | {"planning"},
    "sizing": NUMERICS | {"planning", "io"},
    "viz": NUMERICS | {"io", "sizing"},
    "report": NUMERICS | {"symbolic", "planning", "io", "viz", "sizing", "kinedyn"},
    "cli": NUMERICS | {"symbolic", "planning", "io", "viz", "report", "sizing", "kinedyn"},
}

#: file -> packages it may import against the order above, and why (each named in docs/architecture.md)
EXCEPTIONS = {
    "model/robot.py": {"kinematics"},  # Robot.ik_geometry: the IK geometry, worked out on first use, kept
    "io/catalog.py": {"sizing"},  # catalogues are read into sizing's Motor and Gearbox values
    "symbolic/check.py": {"io"},  # the derivation checker loads the robot file a derivation names
}


def _imports(path: Path, package: str) -> set[str]:
    """The kinedyn packages a module imports ("kinedyn" for names taken from the top-level API)."""
    here = list(path.relative_to(SRC).with_suffix("").parts[:-1])
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = here[: len(here) - (node.level - 1)] if node.level > 1 else here
            target = base + (node.module.split(".") if node.module else [])
            if target:
                found.add(target[0])
            else:  # from .. import x: a module of kinedyn, or a name of its top-level API
                for a in node.names:
                    if (SRC / a.name).is_dir() or (SRC / f"{a.name}.py").is_file():
                        found.add(a.name)
                    elif a.name != "__version__":
                        found.add("kinedyn")
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("kinedyn."):
            found.add(node.module.split(".")[1])
        elif isinstance(node, ast.Import):
            found |= {a.name.split(".")[1] for a in node.names if a.name.startswith("kinedyn.")}
    return found - {package}


def test_each_layer_imports_only_the_layers_below_it():
    wrong = []
    for path in sorted(SRC.rglob("*.py")):
        parts = path.relative_to(SRC).with_suffix("").parts
        if len(parts) == 1 and parts[0] in ("__init__", "__main__"):
            continue  # the lazy top-level API and `python -m kinedyn`
        package = parts[0]
        assert package in ALLOWED, f"{package}: place the new package in docs/architecture.md and ALLOWED here"
        rel = path.relative_to(SRC).as_posix()
        extra = _imports(path, package) - ALLOWED[package] - EXCEPTIONS.get(rel, set())
        wrong += [f"{rel} imports {p}" for p in sorted(extra)]
    assert not wrong, wrong
