"""The ``reason`` text of an IK result: one line per target, assembled from a solver's diagnostics."""

from __future__ import annotations

import math

import numpy as np

from . import inverse_lowdof as _lo
from .inverse_analytic import PositionDiagnostics
from .inverse_numeric import NumericDiagnostics
from .inverse_pose import PoseDiagnostics


def notes(diag, batch: tuple) -> np.ndarray:
    """The notes (object array of str, shape ``batch``): how the numeric search ended, or that the
    arm is redundant; "" for the closed forms."""
    N = int(math.prod(batch))
    out = np.full(N, "", dtype=object)
    if isinstance(diag, _lo.LowDofDiagnostics):
        return _lo.notes(diag).reshape(batch)
    if not isinstance(diag, NumericDiagnostics):
        return out.reshape(batch)
    if diag.redundant:
        what = "more than 6 joints for a 6-D pose" if diag.pose else "more than 3 joints for a 3-D position"
        if diag.weights is not None:
            what = f"more joints than the {int(np.count_nonzero(diag.weights))} pose components its weights count"
        out[:] = (f"redundant arm: {what}, so its solutions form a continuum; this is "
                  "the one nearest the reference q0 (0 where not given, moved into the "
                  "joint limits) within the joint limits")
        return out.reshape(batch)
    rounds = np.asarray(diag.rounds).reshape(-1)
    starts = np.asarray(diag.starts).reshape(-1)
    last = np.asarray(diag.last_round).reshape(-1)
    count = np.asarray(diag.solutions).reshape(-1)
    done = np.asarray(diag.exhausted).reshape(-1)
    for i in range(N):
        r, k = int(rounds[i]), int(count[i])
        head = (f"numeric search: {k} distinct solution{'s' if k != 1 else ''} from {int(starts[i])} starts in {r} "
                f"round{'s' if r != 1 else ''}; ")
        out[i] = head + (f"the last round found no new solution (stopped after its {int(last[i])} starts found nothing "
                         "new)" if done[i] else "stopped at the round limit while still finding new solutions (there "
                         "may be more)")
    return out.reshape(batch)


def reasons(diag, batch: tuple, dropped=None) -> np.ndarray:
    """The reasons (object array of str, shape ``batch``) for a solver's diagnostics; ``dropped``
    (N,) marks targets whose solutions the joint limits all removed."""
    N = int(math.prod(batch))
    if isinstance(diag, PositionDiagnostics):
        out = _position_reasons(diag, N)
    elif isinstance(diag, PoseDiagnostics):
        out = _pose_reasons(diag, N)
    elif isinstance(diag, _lo.LowDofDiagnostics):
        out = _lo.reasons(diag)
    else:
        out = _numeric_reasons(diag, N)
    if dropped is not None:
        out = _join([out, np.where(np.asarray(dropped).reshape(-1), "no solution within the joint limits", "")],
                    out.shape)
    return out.reshape(batch)


def _fmt(x) -> np.ndarray:
    return np.char.mod("%.4g", np.asarray(x, dtype=float))


def _join(parts: list[np.ndarray], shape) -> np.ndarray:
    """Join string arrays with '; ', skipping empty ones."""
    out = np.full(shape, "", dtype=object)
    for part in parts:
        part = part.astype(object)
        sep = np.where((out != "") & (part != ""), "; ", "")
        out = out + sep + part
    return out


def _position_reasons(d: PositionDiagnostics, N) -> np.ndarray:
    g = d.geom
    flagged = np.flatnonzero(~d.reachable | d.boundary | d.waist_axis | d.shoulder_free)
    out = np.full(N, "", dtype=object)
    if flagged.size == 0:
        return out
    f = {k: np.asarray(getattr(d, k))[flagged] for k in ("reachable", "boundary", "stretched", "folded",
                                                          "cylinder", "waist_axis", "shoulder_free", "distance",
                                                          "beyond", "R", "rho")}
    M = flagged.size
    far = np.char.add(np.char.add("out of reach by ", _fmt(f["distance"])), " m: ")
    R, rho = _fmt(f["R"]), _fmt(f["rho"])
    why = np.where(
        f["beyond"] == 1,
        np.char.add(np.char.add(R, " m from the shoulder, the stretched arm reaches "),
                    f"{g.r_max:.6g} m"),
        np.where(
            f["beyond"] == 2,
            np.char.add(np.char.add(R, " m from the shoulder, the folded arm comes no closer than "),
                        f"{g.r_min:.6g} m"),
            np.char.add(np.char.add(rho, " m from the waist axis, inside the cylinder of radius "),
                        f"{abs(g.h):.6g} m that the shoulder offset leaves")))
    parts = [np.where(~f["reachable"], np.char.add(far, why), "")]
    ok = f["reachable"]
    parts.append(np.where(ok & f["stretched"], "on the workspace boundary: arm stretched, elbow branches "
                          "coincide", ""))
    parts.append(np.where(ok & f["folded"], "on the workspace boundary: arm folded, elbow branches "
                          "coincide", ""))
    parts.append(np.where(ok & f["cylinder"], "on the workspace boundary: on the shoulder-offset "
                          "cylinder, front and back branches coincide", ""))
    q1 = np.broadcast_to(d.q1_free, (N,))[flagged]
    q2 = np.broadcast_to(d.q2_free, (N,))[flagged]
    parts.append(np.where(ok & f["waist_axis"], np.char.add(np.char.add(
        "on the waist axis: q1 is free, set to ", _fmt(q1)), " (front and back branches coincide)"), ""))
    parts.append(np.where(ok & f["shoulder_free"], np.char.add(
        "at the shoulder point: q2 is free, set to ", _fmt(q2)), ""))
    out[flagged] = _join(parts, (M,))
    return out


def _numeric_reasons(d: NumericDiagnostics, N) -> np.ndarray:
    out = np.full(N, "", dtype=object)
    idx = np.flatnonzero(~d.found)
    if idx.size == 0:
        return out
    res = np.char.add(np.char.add("best position residual ", _fmt(d.best_perr[idx])), " m")
    if d.best_oerr is not None:
        res = np.char.add(np.char.add(np.char.add(res, ", orientation "), _fmt(d.best_oerr[idx])),
                          " rad")
    starts = np.asarray(d.starts).reshape(-1)[idx]
    rounds = np.asarray(d.rounds).reshape(-1)[idx]
    ran = np.array([f"from {s} start{'s' if s != 1 else ''} in {r} round{'s' if r != 1 else ''}"
                    for s, r in zip(starts.tolist(), rounds.tolist(), strict=True)], dtype=object)
    msg = np.char.add(np.char.add(f"no solution found within tol = {d.tol:.3g} m ", ran.astype(str)),
                      f" (at most {d.max_iter} iterations each): ")
    msg = np.char.add(msg, res)
    msg = np.char.add(msg, "; the target is out of reach, or near a singular configuration (kd.ik in Python "
                      "can search longer: a larger max_iter or n_starts, or a looser tol)")
    if d.beyond_reach is not None:
        beyond = d.beyond_reach[idx]
        far = np.char.add(np.char.add(np.char.add(np.char.add(
            "out of reach by at least ", _fmt(beyond)), " m: the target is "),
            _fmt(d.base_distance[idx])),
            f" m from the base, the arm reaches at most {d.reach:.4g} m")
        msg = np.where(beyond > d.tol, far, msg)
    if d.closest is not None:  # a pose an arm of fewer than 6 joints cannot hold: how close it comes
        how = ("the weighted least-squares minimum" if d.weights is not None else "the least-squares minimum")
        msg = np.array([f"not reachable: the closest pose is {math.degrees(a):.4g} deg / {1e3 * m:.4g} mm away "
                        f"(numeric, {how} of the position error over the arm's size and the rotation error: "
                        f"its joints cannot hold every pose)" for a, m in zip(d.closest.angle[idx],
                                                                             d.closest.distance[idx], strict=True)],
                       dtype=object)
    out[idx] = msg
    return out


def _pose_reasons(d: PoseDiagnostics, N) -> np.ndarray:
    """One pose at a time for the flagged ones (they are few)."""
    spherical = d.family == "spherical wrist"
    point = "the wrist centre" if spherical else "the wrist point (where axes 5 and 6 meet)"
    flagged = np.flatnonzero(~d.valid.all(-1) | d.shoulder_free | d.cylinder | d.stretched.any(-1)
                             | d.folded.any(-1) | d.q2_free.any(-1) | d.wrist_singular.any(-1))
    out = np.full(N, "", dtype=object)
    free = np.broadcast_to(d.free, (N, 6))
    for i in flagged:
        parts = []
        reach = d.valid[i].any()
        # (the distance is to the nearest point the arm reaches, over every q1: PoseDiagnostics.distance;
        # the numbers after it are those at the q1 that keeps the point at its offset along axis 2)
        if d.cylinder_gap[i] > 0 and not reach:
            away = abs(d.d1) - d.cylinder_gap[i]
            more = ("" if d.distance[i] <= d.cylinder_gap[i] * (1 + 1e-9) + 1e-12 else
                    " (and the arm falls short of the cylinder there)")
            parts.append(f"{point} is out of reach by {d.distance[i]:.4g} m: it is {away:.4g} m from axis 1, "
                         f"inside the cylinder of radius {abs(d.d1):.4g} m that the shoulder offset leaves{more}")
        elif not reach and d.distance[i] > 0:
            side = int(np.argmin(d.elbow_gap[i]))
            dist = d.plane_distance[i, side]
            how = (f"the stretched arm reaches {d.r_max:.4g} m" if d.elbow_far[i, side] else
                   f"the folded arm comes no closer than {d.r_min:.4g} m")
            which = "it" if spherical else "the point of axis 4 that the pose fixes"
            off = ("" if d.distance[i] >= d.elbow_gap[i, side] * (1 - 1e-9) - 1e-12 else
                   f" (nearer off that plane: offset {abs(d.d1):.4g} m along axis 2)")
            parts.append(f"{point} is out of reach by {d.distance[i]:.4g} m: {which} is {dist:.4g} m from the "
                         f"shoulder axis (axis 2) in the arm's plane, {how}{off}")
        elif not reach and not d.wrist_ok[i].any():
            parts.append("the wrist cannot turn to this orientation")
        if not reach and d.distance[i] > 0:
            parts.append(_lo.NEAREST_SLOTS)
        if reach:
            if d.shoulder_free[i]:
                parts.append(f"on the waist axis: {point} is on axis 1 (shoulder singularity), q1 is free, set "
                             f"to {free[i, 0]:.4g} (front and back branches coincide)")
            if d.cylinder[i]:
                parts.append("on the workspace boundary: on the shoulder-offset cylinder, front and back "
                             "branches coincide")
            if d.stretched[i].any():
                parts.append("on the workspace boundary: arm stretched, elbow branches coincide")
            if d.folded[i].any():
                parts.append("on the workspace boundary: arm folded, elbow branches coincide")
            if d.q2_free[i].any():
                parts.append(f"at the shoulder axis: q2 is free, set to {free[i, 1]:.4g}")
            if d.wrist_singular[i].any():
                if spherical:
                    parts.append("wrist singular: axes 4 and 6 in line, only q4 + q6 (or q4 - q6) is fixed; q4 "
                                 f"set to {free[i, 3]:.4g} (flip and noflip coincide)")
                else:
                    moved = np.nan if d.q6_moved is None else d.q6_moved[i]
                    taken = (f"{free[i, 5]:.4g}" if np.isnan(moved) else
                             f"{moved:.4g}, as at {free[i, 5]:.4g} the arm falls short of axis 4's point")
                    parts.append("wrist singular: axis 6 parallel to axes 2-4, only q2 + q3 + q4 + q6 (signed) "
                                 f"is fixed; q6 set to {taken} (flip and noflip coincide)")
        out[i] = "; ".join(parts)
    return out
