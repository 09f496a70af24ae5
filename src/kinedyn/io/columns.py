"""The one naming scheme of kinedyn's CSV columns (``traj --csv``, ``torques --csv``, ``simulate --csv`` and the
report's ``data/motionK.csv``), documented in docs/conventions.md ("CSV files").

A column is ``<quantity><joint>`` for a per-joint quantity (``q1``, ``qd2``, ``tau3``, ``power1``; joints
count from 1), ``<quantity><joint>_<part>`` for a part of it (``tau2_gravity``), and a bare name for a single
quantity (``t``, ``x``, ``y``, ``z``, ``energy``). Values are SI whatever the command's ``--deg``: t in s,
q in rad (m for a prismatic joint), qd in rad/s (m/s), qdd in rad/s^2 (m/s^2), x y z (the tool point in the
world frame) in m, tau in N m (N), power in W, energy in J. Columns come in that order.
"""

from __future__ import annotations

#: The parts of tau, in the order their columns follow ``tau1..taun``; a part not listed (one the library
#: adds later) follows them in the order it comes.
TAU_PARTS = ("inertial", "coriolis", "gravity", "friction", "rotor", "external")


def tau_parts(parts) -> list[str]:
    """The part names of a ``torque_components`` dict (every key but ``"total"``) in column order."""
    known = [k for k in TAU_PARTS if k in parts]
    return known + [k for k in parts if k != "total" and k not in known]


def motion_columns(n: int, *, t, q=None, qd=None, qdd=None, hand=None, tau=None, power=None, energy=None):
    """``(names, arrays)`` of a motion's samples in the one scheme, for ``numpy.column_stack(arrays)``.

    ``t`` (T,); ``q``, ``qd``, ``qdd``, ``power`` (T, n); ``hand`` (T, 3), the tool point; ``tau`` (T, n),
    or a ``torque_components`` dict of (T, n) arrays: ``"total"`` and its parts (``tau1_inertial``, ...);
    ``energy`` (T,). Absent quantities (None) have no columns.
    """
    names, arrays = ["t"], [t]

    def per_joint(label, arr):
        if arr is not None:
            names.extend(f"{label}{i}" for i in range(1, n + 1))
            arrays.append(arr)

    per_joint("q", q)
    per_joint("qd", qd)
    per_joint("qdd", qdd)
    if hand is not None:
        names.extend(("x", "y", "z"))
        arrays.append(hand)
    if isinstance(tau, dict):
        per_joint("tau", tau["total"])
        for part in tau_parts(tau):
            names.extend(f"tau{i}_{part}" for i in range(1, n + 1))
            arrays.append(tau[part])
    else:
        per_joint("tau", tau)
    per_joint("power", power)
    if energy is not None:
        names.append("energy")
        arrays.append(energy)
    return names, arrays
