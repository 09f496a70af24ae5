"""Joint limits along a Cartesian path: each joint's path moved by whole turns into its limits."""

from __future__ import annotations

import math

import numpy as np

from .errors import JointValue, PathError, _fmt


def _within_limits(robot, kind, label, t, p, qu):
    """The unwrapped joint path moved by whole turns (per joint) into the joint limits, or a
    PathError at the first sample that no such turn can bring inside."""
    lim = np.asarray(robot.joint_limits, dtype=float)
    if np.all(np.isinf(lim)):
        return qu
    slack = 1e-12 * np.maximum(1.0, np.where(np.isfinite(lim), np.abs(lim), 0.0))
    lo, hi = lim[:, 0] - slack[:, 0], lim[:, 1] + slack[:, 1]
    out = qu.copy()
    for j in range(robot.dof):
        if np.isinf(lim[j]).all():
            continue
        shifts = [0.0]
        if robot.revolute[j]:  # the whole turns that could bring the path's range inside
            k0 = math.floor((lo[j] - qu[:, j].max()) / (2 * math.pi))
            k1 = math.ceil((hi[j] - qu[:, j].min()) / (2 * math.pi))
            shifts = sorted((2 * math.pi * k for k in range(k0, k1 + 1)), key=abs)
        for sh in shifts:
            if np.all((qu[:, j] + sh >= lo[j]) & (qu[:, j] + sh <= hi[j])):
                out[:, j] = qu[:, j] + sh
                break
        else:
            x = qu[:, j] + (shifts[0] if shifts else 0.0)
            bad = int(np.flatnonzero((x < lo[j]) | (x > hi[j]))[0])
            rev = bool(robot.revolute[j])
            values = (JointValue((float(lim[j, 0]), float(lim[j, 1])), rev), JointValue(float(x[bad]), rev))
            raise PathError(f"the {kind} leaves joint {j + 1}'s limits {{0}} on branch {label} at t = {t[bad]:.6g} s, "
                            f"at p = {_fmt(p[bad])} (q{j + 1} = {{1}})", float(t[bad]), p[bad],
                            "leaves the joint limits", values)
    return out
