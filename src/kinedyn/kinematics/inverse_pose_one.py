"""Closed-form tool-pose IK of 6R arms for one pose in plain Python floats (:func:`solve_one`).

The same formulas as the batched :func:`.inverse_pose.solve`, step by step (the steps, the slot
order and the labels are described there), for a single ``ik`` call, where numpy's per-call cost
would be most of the time: for a spherical wrist the components across axis 4 of Rot(h5, q5) h6
written out as sums in cos q5 and sin q5; for a wrist whose axis 5 is at right angles to axes 4 and
6 the flip from the noflip. A pose next to a boundary or a singularity, or with no valid slot, is
left to the batched path (None), which flags it. The batched version is the reference this one is
tested against (tests/test_ik_pose.py).
"""

from __future__ import annotations

import math

import numpy as np

from .inverse_analytic import _wrap1
from .inverse_pose import _ARM_SLOTS, _NEAR
from .inverse_pose_geometry import PoseGeometry


# Plain floats cost about 30 ns an operation and a list comprehension (a function call) some 300 ns,
# so vectors are 3-element lists combined by the small helpers below, each written out.
def solve_one(g: PoseGeometry, T):
    """The eight solutions for one pose ``T`` (4, 4) in plain Python floats: ``(q, valid)``, a list of
    48 floats (slot j's joints at 6 j ... 6 j + 5; angles in (-pi, pi] but for an atan2's -pi, which the
    angle rule of :class:`IKSolutions` wraps) and a list of 8 bools, or None when the pose needs the
    batched path for its diagnostics (no slot valid, a boundary, a singularity, a wrist that cannot
    turn there)."""
    k = g.k1 if hasattr(g, "k1") else _floats(g)
    R = [[float(x) for x in row[:3]] for row in np.asarray(T)[:3]]
    p = [float(T[0][3]), float(T[1][3]), float(T[2][3])]
    return _one(k, R, p)


def _one(k, R, p):
    o1, tol = k["o1"], k["tol"]
    c = _mv(R, k["c_tool"])
    v = [c[0] + p[0] - o1[0], c[1] + p[1] - o1[1], c[2] + p[2] - o1[2]]   # the wrist point less o1
    A, B, C = _mtv(k["K1"], v)
    rho = math.hypot(A, B)
    e = k["d1"] - C
    if rho <= tol or (rho - abs(e)) / k["s12"] <= tol:   # on or inside the cylinder, or on axis 1
        return None
    delta1 = math.acos(e / rho)
    phi1 = math.atan2(B, A)
    P = k["P_cols"]
    vx, vy, vcx, vcy, vh = _dot(v, P[0]), _dot(v, P[1]), _dot(v, P[2]), _dot(v, P[3]), _dot(v, P[4])
    h1e, t0 = k["h1e"], k["t0"]
    g6 = _mv(R, k["h6_tool"])                         # the target's axis 6
    spherical = k["spherical"]
    if spherical:
        gx = _mv(R, k["x6_tool"])                     # ... and its x6
    else:
        R0 = k["R0"]
        M = [_mv(R0, R[0]), _mv(R0, R[1]), _mv(R0, R[2])]   # M = R R0^T = R1 R2 ... R6
    q = [0.0] * 48         # slot j's joints at 6 j ... 6 j + 5
    valid = [True] * 8
    s3, s4, front = k["s3"], k["s4"], k["front"]
    slots = _SLOT if front * k["up"] > 0 else _SLOT_ELBOWS_SWAPPED
    for si, q1 in enumerate((phi1 - front * delta1, phi1 + front * delta1)):
        c1, s1 = math.cos(q1), math.sin(q1)
        q1 = _wrap(q1)
        vk = vh * (1.0 - c1)
        tx = c1 * vx + s1 * vcx + vk * h1e[0] + t0[0]   # the wrist point with q1 undone, in the arm's plane
        ty = c1 * vy + s1 * vcy + vk * h1e[1] + t0[1]
        if spherical:
            arms = _elbow_one(k, tx, ty)
            if arms is None:
                return None
            u6, ux = _turn1(k["h1"], c1, -s1, g6), _turn1(k["h1"], c1, -s1, gx)   # R1^T g6, R1^T gx
            for ei, (th3, q2, ok) in enumerate(arms):
                wrist = _spherical_wrist_one(k, q2 + th3, u6, ux)
                if wrist is None:
                    return None
                q3 = _wrap(s3 * th3)
                for wi, (q4, q5, q6, turns) in enumerate(wrist):
                    j = slots[si][ei][wi]
                    q[6 * j:6 * j + 6] = q1, q2, q3, q4, q5, q6
                    valid[j] = ok and turns
        else:
            wrist = _parallel_wrist_one(k, M, g6, c1, s1)
            if wrist is None:
                return None
            hx, hy = k["hand"]
            for wi, (q5, q6, theta, turns) in enumerate(wrist):
                cth, sth = math.cos(theta), math.sin(theta)
                arms = _elbow_one(k, tx - (hx * cth - hy * sth), ty - (hx * sth + hy * cth))
                if arms is None:
                    return None
                for ei, (th3, q2, ok) in enumerate(arms):
                    j = slots[si][ei][wi]
                    q[6 * j:6 * j + 6] = q1, q2, _wrap(s3 * th3), _wrap(s4 * (theta - q2 - th3)), q5, q6
                    valid[j] = ok and turns
    return (q, valid) if any(valid) and math.isfinite(sum(q)) else None   # (finite: the batched path's check)


_SLOT = [[[2 * _ARM_SLOTS.index((si, ei)) + wi for wi in (0, 1)] for ei in (0, 1)] for si in (0, 1)]
# front * up = -1: the elbow roots come in the other order (front = -1: the shoulder roots come in the other
# order, phi + delta first, and so do their elbow roots; up = -1: up is the other elbow root)
_SLOT_ELBOWS_SWAPPED = [[[2 * _ARM_SLOTS.index((si, 1 - ei)) + wi for wi in (0, 1)] for ei in (0, 1)] for si in (0, 1)]


def _wrap(x):
    """x wrapped to (-pi, pi], as the angle rule does (most of the closed form's angles already are)."""
    return x if -math.pi < x <= math.pi else _wrap1(x)


def _elbow_one(k, tx, ty):
    """The planar arm's two (theta3, q2, reached) for the in-plane target, or None on a boundary.
    Beyond reach the cosine is clipped (the arm points at the target) and reached is False."""
    lu, lf, tol = k["lu"], k["lf"], k["tol"]
    dist = math.hypot(tx, ty)
    far, near = dist - (lu + lf), abs(lu - lf) - dist
    if abs(far) <= tol or abs(near) <= tol or dist <= tol:
        return None
    ok = far < 0.0 and near < 0.0
    cosd = 0.5 * (dist * dist - lu * lu - lf * lf) / (lu * lf)
    delta3 = math.acos(1.0 if cosd > 1.0 else -1.0 if cosd < -1.0 else cosd)
    (ux, uy), (fx, fy) = k["upper"], k["fore"]
    res = []
    for th3 in (k["phi3"] - delta3, k["phi3"] + delta3):
        ct, st = math.cos(th3), math.sin(th3)
        ax, ay = ux + fx * ct - fy * st, uy + fx * st + fy * ct
        res.append((th3, math.atan2(ax * ty - ay * tx, ax * tx + ay * ty), ok))
    return res


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _mv(R, x):
    """R x for a 3x3 R given by its rows."""
    r0, r1, r2 = R
    x0, x1, x2 = x
    return [r0[0] * x0 + r0[1] * x1 + r0[2] * x2, r1[0] * x0 + r1[1] * x1 + r1[2] * x2,
            r2[0] * x0 + r2[1] * x1 + r2[2] * x2]


def _mtv(R, x):
    """R^T x for a 3x3 R given by its rows."""
    r0, r1, r2 = R
    x0, x1, x2 = x
    return [r0[0] * x0 + r1[0] * x1 + r2[0] * x2, r0[1] * x0 + r1[1] * x1 + r2[1] * x2,
            r0[2] * x0 + r1[2] * x1 + r2[2] * x2]


def _turn1(kv, c, s, x):
    """x turned about the unit axis kv by the angle (cos c, sin s), plain floats."""
    k0, k1, k2 = kv
    x0, x1, x2 = x
    m = (k0 * x0 + k1 * x1 + k2 * x2) * (1.0 - c)
    return [x0 * c + (k1 * x2 - k2 * x1) * s + m * k0,
            x1 * c + (k2 * x0 - k0 * x2) * s + m * k1,
            x2 * c + (k0 * x1 - k1 * x0) * s + m * k2]


def _combo(c, s, V):
    """c V[0] + s V[1] + V[2] for the constant vectors V: a constant vector turned (see _floats)."""
    a, b, z = V
    return [c * a[0] + s * b[0] + z[0], c * a[1] + s * b[1] + z[1], c * a[2] + s * b[2] + z[2]]


def _roots5(k, e5, cross):
    """(noflip, flip, the wrist turns there) for q5, or None next to a singularity or the edge of
    what the wrist can reach (where the batched path clips the cosine, or polishes; see
    ``PoseDiagnostics.wrist_edge``). e5 and cross are m . w and |m x w| for the axis m q5 is measured
    against and the target's axis 6 w; the root width comes from their angle beta as in
    :func:`.inverse_pose._q5`."""
    x = e5 - k["C5"]
    ok = abs(x / k["rho5"]) <= 1.0 + 1e-10
    if k["right"]:
        width = cross
    else:
        lo, hi = k["beta5"]
        beta = math.atan2(cross, e5)
        prod = (math.sin(0.5 * (beta + lo)) * math.sin(0.5 * (beta - lo)) * math.sin(0.5 * (hi + beta))
                * math.sin(0.5 * (hi - beta)))
        width = 2.0 * math.sqrt(prod) if prod > 0.0 else 0.0
    delta = math.atan2(width, x)
    if ok and (delta < 1e-6 or delta > math.pi - 1e-6):
        return None
    delta *= k["s5"]                 # noflip first (PoseGeometry's wrist order)
    return (k["phi5"] - delta, k["phi5"] + delta), ok


def _norm_cross(a, b):
    """|a x b|, plain floats."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    x, y, z = a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0
    return math.sqrt(x * x + y * y + z * z)


def _spherical_wrist_one(k, psi, u6, ux):
    """(q4, q5, q6, turns) noflip and flip for frame 3 turned by q1 and psi = q2 + theta3; u6, ux are
    the target's axis 6 and x6 with q1 undone. None at or next to a singularity.

    With axis 5 at right angles to axes 4 and 6 (``right``) the flip is the noflip turned round:
    (q4 + pi, 2 phi5 - q5, q6 + pi), since Rot(h4, pi) Rot(h5, t) Rot(h6, pi) = Rot(h5, 2 phi5 - t)
    there (two half turns about axes across h5, phi5 apart, make a turn by 2 phi5 about it)."""
    h4 = k["h4"]
    cp, sp = math.cos(psi), math.sin(psi)
    w6 = _turn1(k["h2"], cp, -sp, u6)                        # W h6
    e5 = _dot(h4, w6)
    wm_x, wm_y = _dot(w6, k["xm"]), _dot(w6, k["ym"])        # ... across h4 (|h4 x W h6| its length)
    roots = _roots5(k, e5, math.hypot(wm_x, wm_y))
    if roots is None:
        return None
    roots, turns = roots
    wx = _turn1(k["h2"], cp, -sp, ux)                        # W x6
    # q4 turns a = R5 h6 = c5 P5 + s5 Q5 + Z5 onto W h6 about h4: the difference of their angles about
    # h4 (as _turn_between), a's components across h4 linear in (c5, s5, 1)
    angle_w = math.atan2(wm_y, wm_x)
    (XP, XQ, XZ), (YP, YQ, YZ) = k["PQZ5_across"]
    res = []
    for q5 in roots:
        c5, s5 = math.cos(q5), math.sin(q5)
        ax, ay = c5 * XP + s5 * XQ + XZ, c5 * YP + s5 * YQ + YZ   # a across h4
        if ax * ax + ay * ay < _NEAR * _NEAR:
            return None
        q4 = _wrap(angle_w - math.atan2(ay, ax))
        # q6 from what is left: Rot(h6, q6) x6 = R5^T R4^T W x6 (exact beside the singularity, where
        # q4 and q6 alone are ill-conditioned but this q6 makes up for q4's rounding)
        y = _turn1(k["h5"], c5, -s5, _turn1(h4, math.cos(q4), -math.sin(q4), wx))
        q6 = math.atan2(_dot(y, k["y6"]), _dot(y, k["x6"]))
        res.append((q4, q5, q6, turns))
        if k["right"]:
            res.append((_half_turn(q4), roots[1], _half_turn(q6), turns))
            break
    return res


def _half_turn(x):
    """x + pi wrapped to (-pi, pi] for an x in [-pi, pi]."""
    return x - math.pi if x > 0.0 else x + math.pi


def _parallel_wrist_one(k, M, g6, c1, s1):
    """(q5, q6, theta) noflip and flip for the shoulder root q1 (c1, s1); None next to a singularity.
    M = R R0^T, g6 the target's axis 6. With axis 5 at right angles to axes 2 and 6 (``right``) the
    flip is (2 phi5 - q5, q6 + pi, theta + pi), as in :func:`_spherical_wrist_one`."""
    g2 = _combo(c1, s1, k["T12"])                            # R1 h2
    roots = _roots5(k, k["s4"] * _dot(g2, g6), _norm_cross(g2, g6))   # against s4 h2, axis 4's way
    if roots is None:
        return None
    roots, turns = roots
    a = _mtv(M, g2)                                          # R0 R^T R1 h2
    h6 = k["h6"]
    angle_a = math.atan2(_dot(a, k["y6"]), _dot(a, k["x6"]))
    (XP, XQ, XZ), (YP, YQ, YZ) = k["T52_across"]
    res = []
    for q5 in roots:
        c5, s5 = math.cos(q5), math.sin(q5)
        bx, by = c5 * XP - s5 * XQ + XZ, c5 * YP - s5 * YQ + YZ  # b = R5^T h2 across h6
        if bx * bx + by * by < _NEAR * _NEAR:
            return None
        q6 = _wrap(math.atan2(by, bx) - angle_a)                # the turn about h6 taking a onto b
        # theta from what is left: Rot(h2, theta) ex = R1^T M R6^T R5^T ex
        y = _turn1(k["h1"], c1, -s1, _mv(M, _turn1(h6, math.cos(q6), -math.sin(q6), _combo(c5, -s5, k["T5x"]))))
        theta = math.atan2(_dot(y, k["ey"]), _dot(y, k["ex"]))
        res.append((q5, q6, theta, turns))
        if k["right"]:   # the flip turned round, as for a spherical wrist (axis 2 in the place of axis 4)
            res.append((roots[1], _half_turn(q6), _half_turn(theta), turns))
            break
    return res


def _turn_parts(axis, x):
    """Rot(axis, t) x = cos t * P + sin t * Q + Z: the constant vectors (P, Q, Z) as lists."""
    z = float(axis @ x) * axis
    return [(x - z).tolist(), np.cross(axis, x).tolist(), z.tolist()]


def _floats(g: PoseGeometry) -> dict:
    """The constants of :func:`solve_one` as Python floats (kept on the geometry)."""
    k = g.k
    h = g.h
    f = {
        "c_tool": g.c_tool.tolist(), "o1": g.o[0].tolist(), "K1": k["K1"].tolist(), "d1": g.d1,
        "tol": g.tol, "s12": k["s12"], "P_cols": k["P"].T.tolist(), "h1e": k["h1e"].tolist(), "t0": k["t0"].tolist(),
        "spherical": g.family == "spherical wrist", "lu": g.l_upper, "lf": g.l_fore, "upper": g.upper.tolist(),
        "fore": g.fore.tolist(), "hand": g.hand.tolist(), "phi3": k["phi3"], "s3": g.s3, "s4": g.s4, "front": g.front,
        "up": g.up, "h1": h[0].tolist(), "h2": h[1].tolist(), "h4": h[3].tolist(), "h6": h[5].tolist(),
        "h6_tool": k["h6_tool"].tolist(), "C5": k["C5"], "rho5": k["rho5"], "phi5": k["phi5"], "s5": k["s5"],
        "right": g.wrist_right_angles, "beta5": k["beta5"], "R0": g.R0.tolist(), "ex": g.ex.tolist(),
        "ey": g.ey.tolist(),
        "h5": h[4].tolist(), "x6": k["x6"].tolist(), "y6": k["y6"].tolist(), "x6_tool": k["x6_tool"].tolist(),
        "T12": _turn_parts(h[0], h[1]), "T56": _turn_parts(h[4], h[5]), "T52": _turn_parts(h[4], h[1]),
        "T5x": _turn_parts(h[4], g.ex), "xm": k["xm"].tolist(), "ym": k["ym"].tolist(),
        # the components across h4 of Rot(h5, t) h6 = cos t P5 + sin t Q5 + Z5, and across h6 of T52's parts
        "PQZ5_across": [[float(k[n] @ e) for n in ("P5", "Q5", "Z5")] for e in (k["xm"], k["ym"])],
        "T52_across": [[float(v @ e) for v in k["T52"]] for e in (k["x6"], k["y6"])],
    }
    object.__setattr__(g, "k1", f)
    return f
