"""Closed-form tool-pose IK of 6R arms by subproblems: up to eight labelled solutions.

The arm's geometry comes from :mod:`.inverse_pose_geometry` (product of exponentials at q = 0,
axes h_i through points o_i, tool pose (R0, p0)). Both families are solved by the same three
steps, each a classical subproblem (Paden-Kahan; Elias and Wen's IK-Geo names them likewise):

1. **q1 (shoulder front / back).** The wrist point c (wrist centre, or where axes 5 and 6 meet) is
   fixed in the tool frame, so the target gives it in the world. Joints 2, 3 (and 4) turn about
   parallel axes and so cannot change its offset along axis 2: ``(Rot(h1, q1) h2) . (c - o1) = d1``.
   That is ``A cos q1 + B sin q1 + C = d1``: two roots phi -+ delta, **front** the one that puts the
   wrist point on the side of axis 1 where the shoulder is (the arm facing it: the side of the plane
   through axes 1 and 2 that ``n = h1 x h2(q1)`` points to, or the other side where the shoulder
   offset a1 points against n, or, without a1, where the arm reaches to the other side at q = 0,
   ``PoseGeometry.front``: the same arm shape whichever way axis 2 was described), **back** the
   other. No root: the wrist
   point is inside the cylinder that the shoulder offset leaves around axis 1 (out of reach). Wrist
   point on axis 1: q1 is free (shoulder singularity).
2. **The wrist (noflip / flip).**
   *Spherical wrist*: with joints 1-3 known, the wrist must turn frame 3 into the target:
   ``R4 R5 R6 = W``; axis 4 against axis 6 fixes q5 (``(Rot(h5, q5) h6) . h4 = h4 . W h6``, two
   roots, **noflip** the wrist bent the way the zero pose bends it, else the lower one as joint 5
   counts: :func:`.inverse_pose_geometry._wrist_order`), then q4 and q6 each by a turn about their axis: q4 the angle
   about axis 4 of W h6 less that of Rot(h5, q5) h6, each from the vector's own components across
   the axis (so that next to the singularity, where both are short, the pose is still held to
   rounding), q6 from what is left. q5's root width delta comes from the angle between axis 4 and
   W h6 (an atan2), not from its cosine, so that it keeps its digits where axes 4 and 6 line up
   (:func:`_q5`). Where the two roots are one (the orientation at the edge of the wrist's reach)
   and rounding put the target a hair past it, the slot is flagged (``wrist_edge``) and ``kd.ik``
   polishes it: the wrist cannot make up there for the rounding of joints 1-3. Axes 4 and 6 in
   line (wrist singularity): only q4 + q6 (or q4 - q6) is fixed, q4 takes the free value. With
   axis 5 at right angles to axes 4 and 6 the flip is the noflip turned round, (q4 + pi,
   2 phi5 - q5, q6 + pi), which the one-pose path uses.
   *Three parallel axes*: turns about axes 2-4 all keep axis 2 where it is, so axis 2 against axis 6
   fixes q5 right after q1 (``(Rot(h5, q5) h6) . m = m(q1) . h6(target)``, m = s4 h2 the way of
   axis 4, so that noflip / flip do not follow the direction of axis 2), then q6, then the sum
   theta = q2 + q3 + q4 (signed by axis direction). Axis 6 parallel to axis 2: q6 is free.
3. **Joints 2 and 3 (elbow up / down)**, a planar two-link arm in the plane across axis 2: q3 from
   the distance to the point it must reach (the wrist centre, or axis 4 for three parallel axes),
   two roots, **up** (for a front solution, h1 pointing up) the one whose (upper arm x forearm) . h2
   is negative, i.e. the elbow above the line from shoulder to wrist in the world (``PoseGeometry.up``
   turns it round where h1 points down as the arm stands); then q2 by a turn; q4 = theta - q2 - q3.
   Stretched or folded elbow: up and down coincide; beyond it, out of reach by how much.

Slots are in :data:`POSE_BRANCHES` order. Every slot holds finite numbers: where a step has no root
the nearest configuration is kept (the cosine clipped) and the slot is invalid. A pose with no valid slot
whose wrist point is out of reach gets each branch's nearest configuration (:func:`_out_of_reach`): nearest
means the wrist point as near the target's as the arm puts it, then the orientation as near as the wrist
turns there (the target's, for a wrist whose axis 5 is at right angles: the tool point is then
``distance`` from the target's); each side's q1 is the least over q1 of that distance reached from its
root (:func:`.inverse_pose_reach.least_over_q1`), the planar arm stretched or folded towards the point.

:func:`solve` is the batched version (numpy, in chunks, so a huge batch needs no huge scratch
arrays); :func:`.inverse_pose_one.solve_one` does one pose in plain Python floats, the same formulas
step by step, for a single ``ik`` call; this batched version is the reference it is tested against
(tests/test_ik_pose.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._batch import chunks
from .inverse_analytic import BRANCHES, wrap_inplace
from .inverse_pose_geometry import PoseGeometry
from .inverse_pose_reach import least_over_q1

WRIST_LABELS = ("noflip", "flip")
#: Slot labels of the pose closed forms: each arm branch, then each wrist solution.
POSE_BRANCHES = tuple(f"{arm}-{w}" for arm in BRANCHES for w in WRIST_LABELS)

# (shoulder root, elbow root) of front-up, front-down, back-up, back-down; roots are (minus, plus)
_ARM_SLOTS = ((0, 0), (0, 1), (1, 1), (1, 0))

_SINGULAR = 1e-13  # |sin| of the angle between the two aligned axes below which a joint is free (q5 from
#                    an atan2 and its root width from the axes' angle, :func:`_q5`, exact up to the singularity)
_NEAR = 1e-7       # ... within which the one-pose path leaves the pose to the batched one
#: Values a pose counted against the chunk budget: BUDGET / 256 = 2048 poses a chunk, so that an (8, Nc)
#: slot array is 128 KB, below malloc's threshold for handing memory back to the system (larger ones
#: are mapped and page-faulted anew for every temporary: 4096 poses a chunk is 1.3x slower).
_WIDTH = 256
#: ... and a pose out of reach, whose search (:func:`_workspace_distance`) holds arrays of 36 q1 values per pose.
_FAR_WIDTH = 4 * _WIDTH


@dataclass(frozen=True, eq=False)
class PoseDiagnostics:
    """What the pose closed form found besides the angles; arrays over the N poses solved.

    ``valid`` (N, 8): the slot solves the pose. ``cylinder_gap`` (N,): how far (m) the wrist point
    is inside the cylinder around axis 1 that the shoulder offset leaves (> 0: out of reach).
    ``elbow_gap`` (N, 2): per shoulder root (front, back), how far (m) the planar arm falls short
    (> 0: out of reach), ``elbow_far`` (N, 2) whether too far (else too near), ``plane_distance``
    (N, 2) the distance (m) from axis 2 to the point the planar arm must reach. ``shoulder_free``,
    ``cylinder`` (N,): wrist point on axis 1 (q1 free) / on the cylinder (front and back coincide).
    ``stretched``, ``folded``, ``q2_free`` (N, 2). ``wrist_ok`` (N, 8): the wrist can turn to the
    orientation; ``wrist_singular`` (N, 8): the free wrist joint (q4, or q6 for three parallel
    axes) took ``free``'s value. ``wrist_edge`` (N, 8): q5's two roots are one (the orientation at
    the edge of what the wrist reaches, there noflip = flip) and rounding put the target a hair past
    it, so the wrist's turn was clipped: the slot holds the pose only to the rounding of the steps
    before the wrist (amplified next to the shoulder's and elbow's boundaries), and ``kd.ik`` takes a
    Gauss-Newton step there. ``distance`` (N,): how far (m) the target is out of reach, the wrist
    point's distance to the points the arm can put it at (:func:`_workspace_distance`; 0 if a slot is
    valid or only the orientation is out of the wrist's reach); where it is > 0, each slot holds its branch's
    nearest configuration (:func:`_out_of_reach`).
    """

    family: str
    valid: np.ndarray
    cylinder_gap: np.ndarray
    elbow_gap: np.ndarray
    elbow_far: np.ndarray
    plane_distance: np.ndarray
    shoulder_free: np.ndarray
    cylinder: np.ndarray
    stretched: np.ndarray
    folded: np.ndarray
    q2_free: np.ndarray
    wrist_ok: np.ndarray
    wrist_singular: np.ndarray
    free: np.ndarray
    distance: np.ndarray
    r_max: float
    r_min: float
    d1: float
    q6_moved: np.ndarray | None = None
    wrist_edge: np.ndarray | None = None


# -- batched -------------------------------------------------------------------------------------
# Layout: in a chunk every quantity is an array whose LAST axis runs over the chunk's poses, led by
# the root axes it has so far: (2 shoulder, Nc) after q1, (2, 2, Nc) after the second step and
# (2, 2, 2, Nc) for the eight slots; each new pair of roots is a new axis just before the poses.
# Broadcasting over leading axes keeps numpy's inner loops long and contiguous (trailing axes of
# length 2 would make them 2 long, 4x slower). Vectors are tuples of their 3 components, each such
# an array: elementwise numpy, no small matrix products.
#
# Trigonometric functions are most of the cost (about 30 ns a value, against 1-2 ns for a product),
# so each angle's cosine and sine come from the numbers it was found from, not from np.cos/np.sin:
# a root phi -+ delta of rho cos(t - phi) = e from cos and sin of phi and delta (angle sums), an
# angle atan2(y, x) as (x, y) / hypot(x, y). An angle turning a vector that has fewer roots than it
# splits the vector once (Rot(k, t) x = cos t P + sin t Q + Z) and combines the parts per root.
def solve(g: PoseGeometry, T: np.ndarray, free=None):
    """Every solution for tool poses ``T`` (N, 4, 4).

    ``free`` (N, 6) or None gives the value of a free joint (q1 on axis 1, q2 at axis 2, the wrist's
    free joint); 0 without it. Returns ``q`` (N, 8, 6) in :data:`POSE_BRANCHES` order, wrapped to
    (-pi, pi], and a :class:`PoseDiagnostics`. Solved in chunks (:func:`kinedyn._batch.chunks`,
    :data:`_WIDTH` values a pose): the scratch arrays stay a few MB for any N, beside the result
    (384 bytes a pose for q, 90 for the diagnostics).
    """
    N = T.shape[0]
    free = None if free is None else np.broadcast_to(free, (N, 6))
    q = np.empty((N, 8, 6))
    out = {name: np.empty(shape, dtype) for name, shape, dtype in _DIAG_FIELDS(N)}
    for s in chunks(N, width=_WIDTH):
        f = (0.0,) * 6 if free is None else tuple(free[s].T)
        _solve_chunk(g, T[s], f, q[s], {k: v[s] for k, v in out.items()})
    # out of reach (rare in a batch): gathered from every chunk, the distance and the nearest slots
    tol = g.tol
    far = np.flatnonzero(~out["valid"].any(-1) & ((out["cylinder_gap"] > tol) | np.all(out["elbow_gap"] > tol, -1)))
    for s in chunks(far.size, width=_FAR_WIDTH):
        i = far[s]
        f = (0.0,) * 6 if free is None else tuple(free[i].T)
        out["distance"][i], q[i] = _out_of_reach(g, T[i], f)
    lu, lf = g.l_upper, g.l_fore
    return q, PoseDiagnostics(family=g.family, free=np.zeros((1, 6)) if free is None else free, r_max=lu + lf,
                              r_min=abs(lu - lf), d1=g.d1, **out)


def _DIAG_FIELDS(N):
    b, f = bool, float
    return (("valid", (N, 8), b), ("cylinder_gap", (N,), f), ("elbow_gap", (N, 2), f), ("elbow_far", (N, 2), b),
            ("plane_distance", (N, 2), f), ("shoulder_free", (N,), b), ("cylinder", (N,), b),
            ("stretched", (N, 2), b), ("folded", (N, 2), b), ("q2_free", (N, 2), b), ("wrist_ok", (N, 8), b),
            ("wrist_singular", (N, 8), b), ("distance", (N,), f), ("q6_moved", (N,), f), ("wrist_edge", (N, 8), b))


class _Angle:
    """An angle array with its cosine and sine (``t``, ``c``, ``s``, all one shape)."""

    __slots__ = ("t", "c", "s")

    def __init__(self, t, c, s):
        self.t, self.c, self.s = t, c, s

    @classmethod
    def atan2(cls, y, x):
        """The angle atan2(y, x); cos and sin are (x, y) / hypot(x, y), (1, 0) where both are 0."""
        r = np.hypot(x, y)
        zero = r == 0.0
        if zero.any():
            x, r = np.where(zero, 1.0, x), np.where(zero, 1.0, r)
        return cls(np.arctan2(y, x), x / r, y / r)

    def put(self, where, value):
        """The angle with ``value`` (broadcasting) where ``where`` is True: a free joint's value."""
        if not where.any():
            return self
        t = np.where(where, value, self.t)
        return _Angle(t, np.where(where, np.cos(t), self.c), np.where(where, np.sin(t), self.s))

    def minus(self, other):
        """self - other, the cosine and sine by the angle difference."""
        return _Angle(self.t - other.t, self.c * other.c + self.s * other.s, self.s * other.c - self.c * other.s)

    def plus(self, other):
        """self + other, the cosine and sine by the angle sum."""
        return _Angle(self.t + other.t, self.c * other.c - self.s * other.s, self.s * other.c + self.c * other.s)


def _root_pair(phi, cd, sd, delta):
    """The two roots phi - delta, phi + delta (..., 2, Nc) as an :class:`_Angle`, from phi (an
    _Angle, or floats (t, c, s)) and delta with its cosine cd and sine sd (..., Nc)."""
    t, cp, sp = (phi.t, phi.c, phi.s) if isinstance(phi, _Angle) else phi
    a, b, c, d = cp * cd, sp * sd, sp * cd, cp * sd
    st = lambda x, y: np.stack([x, y], axis=-2)  # noqa: E731
    return _Angle(st(t - delta, t + delta), st(a + b, a - b), st(c - d, c + d))


def _two_roots(e, rho, phi, width=None, order=1.0):
    """Roots phi -+ delta (..., 2, Nc) of rho cos(t - phi) = e (..., Nc), as an _Angle, and whether
    they exist; clipped where they do not (delta = 0 or pi). ``width``: rho sin(delta) (>= 0, 0 where
    there is no root) known directly, which keeps a near-double root's digits (delta from the
    cosine alone loses half of them next to 0 or pi). ``order = -1``: phi + delta first."""
    cd = e / rho
    ok = np.abs(cd) <= 1.0 + 1e-10
    if width is not None:
        d = _Angle.atan2(width, e)
        return _root_pair(phi, d.c, order * d.s, order * d.t), ok
    cd = np.clip(cd, -1.0, 1.0)
    return _root_pair(phi, cd, order * np.sqrt((1.0 - cd) * (1.0 + cd)), order * np.arccos(cd)), ok


def _q5(g, m, w):
    """q5's roots (noflip, flip) as an _Angle (..., 2, Nc), whether they exist, and whether they were
    clipped to one by rounding (a target a hair past the edge of the wrist's reach), from the axis m that q5
    is measured against and the target's axis 6 w, both turned into the wrist's frame (component arrays,
    unit): ``(Rot(h5, q5) h6) . m = m . w``. The root width comes from the angle beta between m and w (an
    atan2, exact for any beta) and the ends [lo, hi] of the range of beta (``beta5`` of
    :func:`.inverse_pose_geometry._constants`), ``rho5 sin(delta) = 2 sqrt(sin((beta + lo) / 2)
    sin((beta - lo) / 2) sin((hi + beta) / 2) sin((hi - beta) / 2))``, each factor exact where its
    difference is small (with axis 5 at right angles, lo = 0 and hi = pi, it is sin(beta) = |m x w|);
    from cos(delta) alone, delta would lose half its digits next to the double root delta = 0."""
    k = g.k
    e5 = _cdot(w, m)
    cross = _cnorm(_ccross(m, w))
    if g.wrist_right_angles:
        width = cross
    else:
        lo, hi = k["beta5"]
        beta = np.arctan2(cross, e5)
        prod = (np.sin(0.5 * (beta + lo)) * np.sin(0.5 * (beta - lo))
                * np.sin(0.5 * (hi + beta)) * np.sin(0.5 * (hi - beta)))
        width = 2.0 * np.sqrt(np.maximum(prod, 0.0))
    q5, ok = _two_roots(e5 - k["C5"], k["rho5"], k["phi5_cs"], width, order=k["s5"])   # noflip first
    return q5, ok, ok & (width == 0.0) & (not g.wrist_right_angles)


def _pair(x):
    """Component arrays x (..., Nc) with an axis of length 1 before the poses, to meet a root pair."""
    return tuple(c[..., None, :] for c in x)


def _shoulder(g: PoseGeometry, T, free):
    """Step 1 for the chunk's poses T (Nc, 4, 4): the rotations R (3 x 3 nested component arrays), (A, B, C)
    of q1's equation, the wrist point's components vp (see _constants), q1's roots (front, back) as an
    _Angle (2, Nc), the cylinder gap and whether the wrist point is on axis 1 (Nc,)."""
    k = g.k
    tol = g.tol
    Tt = np.ascontiguousarray(np.moveaxis(T[:, :3], 0, -1))   # (3, 4, Nc): rows of R, then p
    R = [[Tt[i, j] for j in range(3)] for i in range(3)]
    o1 = g.o[0]
    v = tuple(_cdot(R[i], g.c_tool) + (Tt[i, 3] - o1[i]) for i in range(3))   # the wrist point less o1
    K1 = k["K1"]
    A, B, C = (_cdot(v, K1[:, j]) for j in range(3))
    phi = _Angle.atan2(B, A)
    rho = np.hypot(A, B)
    e = g.d1 - C
    s12 = k["s12"]
    gap = (np.abs(e) - rho) / s12            # > 0: inside the cylinder around axis 1
    on_axis = (rho / s12 <= tol) & (np.abs(e) / s12 <= tol)
    # (a target a hair inside the cylinder, by rounding, is put on it; one a hair outside keeps its
    # two distinct roots, though it is flagged as on the boundary)
    q1, _ = _two_roots(e, np.where(rho > 0, rho, 1.0), phi, order=g.front)     # (2, Nc): front, back
    q1 = q1.put(on_axis, free[0])
    vp = [_cdot(v, k["P"][:, j]) for j in range(5)]
    return R, (A, B, C), vp, q1, gap, on_axis


def _out_of_reach(g: PoseGeometry, T, free):
    """Poses T (n, 4, 4) out of reach: their distance (n,) (:func:`_workspace_distance`) and slots q (n, 8, 6),
    each side's arm at its nearest q1 (:func:`_nearest`)."""
    R, ABC, vp, q1, _, _ = _shoulder(g, T, free)
    dist, near = _workspace_distance(g, R, vp, ABC, free, q1.t)
    return dist, wrap_inplace(_nearest(g, R, vp, free, near).reshape(6, 8, -1)).transpose(2, 1, 0)


def _solve_chunk(g: PoseGeometry, T, free, q, d):
    tol = g.tol
    # -- 1. q1 ----------------------------------------------------------------------------------
    R, _, vp, q1, gap, on_axis = _shoulder(g, T, free)
    d["cylinder_gap"][:] = np.where(on_axis, 0.0, gap)
    d["shoulder_free"][:] = on_axis
    d["cylinder"][:] = ~on_axis & (np.abs(gap) <= tol)
    tx, ty = _in_plane(g, vp, q1)
    Q = np.empty((6, 2, 2, 2, T.shape[0]))   # joint, shoulder, elbow, wrist root, pose: slot order
    Q[0] = q1.t[:, None, None]
    d["q6_moved"][:] = np.nan
    if g.family == "spherical wrist":
        arm_ok, wrist_ok, sing, edge = _arm_then_wrist(g, R, q1, tx, ty, free, Q, d)
    else:
        arm_ok, wrist_ok, sing, edge = _wrist_then_arm(g, R, q1, tx, ty, free, Q, d)
    slots = lambda x: np.broadcast_to(x, Q.shape[1:]).reshape(8, -1).T  # noqa: E731  (2, 2, 2, Nc) -> (Nc, 8)
    d["wrist_ok"][:] = slots(wrist_ok)
    d["wrist_singular"][:] = slots(sing)
    d["wrist_edge"][:] = slots(edge)
    d["valid"][:] = slots(arm_ok & wrist_ok & (d["cylinder_gap"] <= tol))
    q[:] = wrap_inplace(Q.reshape(6, 8, -1)).transpose(2, 1, 0)
    d["distance"][:] = 0.0     # (out of reach: :func:`solve` sets it, and those poses' slots)


def _in_plane(g, vp, q1):
    """The wrist point with q1 (an _Angle) undone, in the arm's plane relative to axis 2: (tx, ty) of the
    point's projection, from its components vp = v @ P (see _constants)."""
    k = g.k
    c1, s1 = q1.c, q1.s
    vk = vp[4] * (1.0 - c1)
    return (c1 * vp[0] + s1 * vp[2] + vk * k["h1e"][0] + k["t0"][0],
            c1 * vp[1] + s1 * vp[3] + vk * k["h1e"][1] + k["t0"][1])


def _workspace_distance(g, R, vp, ABC, free, roots):
    """How far (m) the wrist point is from the points the arm can put it at (for three parallel axes: with the
    target's orientation), and where the arm comes nearest, for n poses (R, vp, ABC: the chunk's component
    arrays (n,) of those poses; ``roots`` (2, n) the q1 roots, front and back, that the closed form took).

    At a given q1 joints 2 and 3 move the wrist point in the plane across axis 2 at its offset d1 along axis 2,
    over an annulus about axis 2 (r_min to r_max from it; for three parallel axes, the annulus that axis 4's
    point sweeps, shifted by the hand that q1 and the orientation fix, one per root of q5). The point x is
    z = h2(q1) . (x - o1) - d1 off that plane and its projection is rho from axis 2, so it is
    hypot(z, max(rho - r_max, r_min - rho, 0)) from that q1's annulus (:func:`_distance_at`): the least of that
    over q1 (:func:`.inverse_pose_reach.least_over_q1`) is the distance. Only at the roots of z = 0 (where the
    closed form's q1 lies) is it the gap in the arm's plane: a lateral offset d1 makes the nearest point lie off
    it (the PUMA 560 at 2.5 times a pose: 1.9008 m, in the plane 1.9097 m). A q1 whose wrist cannot turn to the
    orientation (three parallel axes, axis 5 not at right angles) is not counted; where none can, 0 (the
    orientation, not the point, is out of reach).

    Returns ``(least (n,), q1 (2, W, n))``: q1 per shoulder side (front, back) and wrist root (W = 1 for a
    spherical wrist, whose wrist point does not depend on it; 2 for three parallel axes), the side's nearest
    (see :func:`.inverse_pose_reach.least_over_q1`)."""
    least, q1 = _least_over_q1(g, R, vp, ABC, free, roots)
    if g.family != "spherical wrist":   # the q1 (if any) where axis 6 lies along axis 2 and q6 is free
        for t, D in _singular_distance(g, R, vp, ABC):
            nearer = D < least
            if nearer.any():
                least = np.where(nearer, D, least)
                front = np.abs(wrap_inplace(t - roots[0])) <= np.abs(wrap_inplace(t - roots[1]))
                q1[0] = np.where(nearer & front, t, q1[0])
                q1[1] = np.where(nearer & ~front, t, q1[1])
    return least, q1


def _least_over_q1(g, R, vp, ABC, free, roots):
    """:func:`.inverse_pose_reach.least_over_q1` of :func:`_distance_at` (extended past the edge of the wrist's
    reach, so that a least at that edge is found): (least (n,), q1 (2, W, n)). The least only over the q1 at
    which the wrist turns to the orientation; 0 where it turns at none of those the search ended at (the
    orientation, not the point, is out of reach)."""
    def f(t, sel, root):
        if sel is None:
            return _distance_at(g, R, vp, ABC, free, t, root, extended=True)
        sub = [[x[sel] for x in row] for row in R], [x[sel] for x in vp], tuple(x[sel] for x in ABC)
        return _distance_at(g, sub[0], sub[1], sub[2], tuple(x if np.ndim(x) == 0 else x[sel] for x in free), t, root,
                            extended=True)

    least, q1 = least_over_q1(f, roots)
    if g.family != "spherical wrist" and not g.wrist_right_angles:
        # the least over the q1 at which the wrist turns: the search's where it turns there, or an edge of those q1
        W = q1.shape[1]
        D = np.stack([_distance_at(g, R, vp, ABC, free, q1[:, w], root=w) for w in range(W)], 1)   # (2, W, n)
        least = np.min(D, (0, 1))
        for t in _wrist_edges(g, R):
            De = np.min(_distance_at(g, R, vp, ABC, free, t[None]), 1)[0]   # (the two roots are one there)
            nearer = De < least
            least = np.where(nearer, De, least)
            front = np.abs(wrap_inplace(t - roots[0])) <= np.abs(wrap_inplace(t - roots[1]))
            for side, here in ((0, front), (1, ~front)):
                q1[side] = np.where(nearer & here, t, q1[side])
        least = np.where(np.isfinite(least), least, 0.0)
    return least, q1


def _wrist_edges(g, R):
    """Three parallel axes, axis 5 not at right angles: the q1 (n,) at the edges of those at which the wrist turns
    to the target's orientation, where the angle beta between axis 2 (the way of axis 4) and the target's axis 6
    with q1 undone, cos(beta) = m . Rot(h1, -q1) g6 = a cos q1 + b sin q1 + c, reaches an end of its range
    (``beta5``): up to four (NaN where there is none)."""
    k = g.k
    m = tuple(g.s4 * x for x in g.h[1])
    P, Q, Z = _parts(g.h[0], _rotate(R, k["h6_tool"]))
    a, b, c = _cdot(P, m), -_cdot(Q, m), _cdot(Z, m)
    rho, phi = np.hypot(a, b), np.arctan2(b, a)
    out = []
    for end in k["beta5"]:
        with np.errstate(invalid="ignore", divide="ignore"):
            delta = np.arccos((math.cos(end) - c) / rho)
        out += [phi - delta, phi + delta]
    return out


def _singular_distance(g, R, vp, ABC):
    """Three parallel axes: the q1 (n,) at which axis 2 (the way of axis 4) lies along the target's axis 6 or
    against it, and the distance there (n,), for each of the two (inf where there is none). There q5 has one
    root (noflip = flip) and q6 is free: it turns theta = q2 + q3 + q4 through a whole turn, and with it the
    hand about the wrist point's projection t, so axis 4's point comes anywhere from ||t| - |hand|| to
    |t| + |hand| from axis 2: the distance is hypot(z, the gap of the nearest of those) (a search over q1
    meets such a q1 only by chance, and the q1 next to it hold theta where the orientation puts it)."""
    k = g.k
    g6 = _rotate(R, k["h6_tool"])
    P, Q, Z = k["T12"]                    # axis 2 at q1: cos q1 P + sin q1 Q + Z
    hn = math.hypot(*g.hand)
    lu, lf = g.l_upper, g.l_fore
    out = []
    for sign in (1.0, -1.0):
        w = tuple(sign * g.s4 * x for x in g6)      # m(q1) = s4 h2(q1) must be this
        t = np.arctan2(_cdot(w, Q), _cdot(w, P))
        q1 = _Angle(t, np.cos(t), np.sin(t))
        m = _ccombo(q1.c, q1.s, P, Q, Z)
        sing = _cnorm(_ccross(tuple(g.s4 * x for x in m), w)) < _SINGULAR
        A, B, C = ABC
        z = A * q1.c + B * q1.s + C - g.d1
        tx, ty = _in_plane(g, vp, q1)
        tn = np.hypot(tx, ty)
        gap = np.maximum(np.maximum(np.abs(tn - hn) - (lu + lf), abs(lu - lf) - (tn + hn)), 0.0)
        out.append((t, np.where(sing, np.hypot(z, gap), np.inf)))
    return out


def _distance_at(g, R, vp, ABC, free, t, root=None, extended=False):
    """hypot(z, gap) of :func:`_workspace_distance` at the shoulder angles t (K, n): how far the wrist point is
    from what the arm reaches at each, (K, W, n) per wrist root (W = 1 for a spherical wrist, 2 for three
    parallel axes; inf where the wrist cannot turn to the orientation there), or (K, n) for the one wrist root
    ``root`` (0 noflip, 1 flip; a spherical wrist's reach does not depend on it). ``extended``: where the wrist
    cannot turn, not inf but the distance with q5 at its nearest (the edge of its reach) plus
    :data:`_PAST_EDGE` times how far (rad) the orientation is past that edge: continuous, and far above
    any distance once past it, so that a search finds a least that lies at the edge."""
    q1 = _Angle(t, np.cos(t), np.sin(t))
    A, B, C = ABC
    z = A * q1.c + B * q1.s + C - g.d1
    tx, ty = _in_plane(g, vp, q1)
    if g.family == "spherical wrist":
        D = np.hypot(z, _planar_gap(g, tx, ty))
        return D if root is not None else D[:, None]
    # the orientation fixes q5 (from axis 6 against axis 2) and theta = q2 + s3 q3 + s4 q4, which turns
    # v = Rot(h5, q5) h6 onto u = Rot(h1, -q1) g6 (the target's axis 6 with q1 undone) about axis 2: theta is
    # u's angle about axis 2 less v's (the solver's q6 is not needed for it; at the singularity, where v lies
    # along axis 2, theta is free and :func:`_singular_distance` counts it)
    k = g.k
    u = _cturn(g.h[0], q1.c, -q1.s, _rotate(R, k["h6_tool"]))                      # (K, n)
    q5, wrist_ok, _ = _q5(g, tuple(g.s4 * x for x in g.h[1]), u)                    # (K, 2, n)
    if root is not None:
        q5 = _Angle(q5.t[:, root:root + 1], q5.c[:, root:root + 1], q5.s[:, root:root + 1])
    v = _ccombo(q5.c, q5.s, k["P5"], k["Q5"], k["Z5"])                               # (K, W, n)
    theta = _turn_between(_pair(u), v, g.ex, g.ey)
    hx, hy = g.hand
    gap = _planar_gap(g, tx[:, None] - (hx * theta.c - hy * theta.s), ty[:, None] - (hx * theta.s + hy * theta.c))
    D = np.hypot(z[:, None], gap)
    if extended and not g.wrist_right_angles:
        m = tuple(g.s4 * x for x in g.h[1])
        beta = np.arctan2(_cnorm(_ccross(m, u)), _cdot(u, m))
        lo, hi = k["beta5"]
        past = np.maximum(np.maximum(lo - beta, beta - hi), 0.0)
        D = D + (_PAST_EDGE * (g.scale + np.hypot(*vp[:2]))) * past[:, None]
    elif not g.wrist_right_angles:
        D = np.where(wrist_ok[:, None], D, np.inf)
    return D if root is None else D[:, 0]


#: m per rad (times the arm's size and the wrist point's distance from axis 1, m) that :func:`_distance_at`'s
#: extended distance grows by past the edge of the wrist's reach
_PAST_EDGE = 1e6


def _nearest(g, R, vp, free, q1):
    """The slots (6, 2, 2, 2, n) of n poses out of reach: each side's arm at its nearest q1 (2, W, n) of
    :func:`_workspace_distance`, the planar arm pointing at the point it must reach (stretched beyond it,
    folded inside it: the nearest point of its annulus), the wrist turned to the target as at any q1."""
    n = vp[0].shape[-1]
    Q = np.empty((6, 2, 2, 2, n))
    scratch = {name: np.empty(shape, dtype) for name, shape, dtype in _DIAG_FIELDS(n)}
    for w in range(q1.shape[1]):
        a = _Angle(q1[:, w], np.cos(q1[:, w]), np.sin(q1[:, w]))
        tx, ty = _in_plane(g, vp, a)
        Qw = np.empty_like(Q)
        Qw[0] = a.t[:, None, None]
        (_arm_then_wrist if g.family == "spherical wrist" else _wrist_then_arm)(g, R, a, tx, ty, free, Qw, scratch)
        if q1.shape[1] == 1:
            return Qw
        Q[:, :, :, w] = Qw[:, :, :, w]
    return Q


def _planar_gap(g, tx, ty):
    """How far (m) the in-plane point (tx, ty) is from the annulus the planar arm reaches (0 inside it)."""
    dist = np.hypot(tx, ty)
    return np.maximum(np.maximum(dist - (g.l_upper + g.l_fore), abs(g.l_upper - g.l_fore) - dist), 0.0)


def _reaching_free_q6(g, tx, ty, theta, q6, short, theta_of):
    """Where the wrist is singular (axes 4 and 6 in line, q6 free) and the free value leaves the planar arm
    short of axis 4's point, the q6 nearest it that the arm reaches: (theta, q6) as _Angles (2, 2, Nc).

    With axis 6 along axis 2, q6 turns theta one for one (theta(q6) = theta(free) + sigma (q6 - free),
    sigma = +-1), and theta turns the hand (hx, hy) about the wrist point t = (tx, ty): axis 4's point
    t - Rot(theta) (hx, hy) lies at the distance r from axis 2 with
    r^2 = |t|^2 + |h|^2 - 2 |t| |h| cos(theta + beta_h - beta_t). The arm reaches r in [|lu - lf|, lu + lf];
    r is taken in the middle half of what both allow, nearest the free value's, and theta the root nearest
    the free one's (a target out of every r stays short, its gap the least there is)."""
    hx, hy = g.hand
    hn, tn = math.hypot(hx, hy), np.hypot(tx, ty)
    lo, hi = abs(g.l_upper - g.l_fore), g.l_upper + g.l_fore
    lo, hi = np.maximum(lo, np.abs(tn - hn)), np.minimum(hi, tn + hn)
    if hn == 0.0:
        return theta, q6
    r_now = np.hypot(tx - (hx * theta.c - hy * theta.s), ty - (hx * theta.s + hy * theta.c))
    margin = np.maximum(hi - lo, 0.0) / 4
    r = np.where(lo <= hi, np.clip(r_now, lo + margin, hi - margin), np.where(r_now < lo, lo, hi))
    cos = np.clip((tn * tn + hn * hn - r * r) / (2 * np.where(tn > 0, tn, 1.0) * hn), -1.0, 1.0)
    base = np.arctan2(ty, tx) - math.atan2(hy, hx)
    roots = base[None] + np.array([-1.0, 1.0]).reshape(2, *([1] * base.ndim)) * np.arccos(cos)[None]
    turn = wrap_inplace(roots - theta.t[None])
    turn = np.where(np.abs(turn[0]) <= np.abs(turn[1]), turn[0], turn[1])
    step = _Angle(q6.t + np.pi / 2, -q6.s, q6.c)                          # q6 + pi/2
    sigma = np.sign(wrap_inplace(theta_of(step).t - theta.t))              # +-1 where singular
    t_new = np.where(short, theta.t + turn, theta.t)
    q6_new = np.where(short, q6.t + sigma * turn, q6.t)
    return (_Angle(t_new, np.cos(t_new), np.sin(t_new)),
            _Angle(wrap_inplace(q6_new), np.cos(q6_new), np.sin(q6_new)))


# the elbow roots of the back shoulder root in the other order (and of both where up is -1)
_BACK = np.array([1.0, -1.0])


def _elbow(g, tx, ty, free2):
    """The planar arm: (theta3, q2) (2 shoulder, ..., 2 elbow, Nc) as _Angles for the in-plane
    targets (tx, ty) (2 shoulder, ..., Nc), elbow roots ordered (up, down) for either shoulder
    root, and the elbow diagnostics (shape of tx)."""
    k = g.k
    lu, lf = g.l_upper, g.l_fore
    tol = g.tol
    dist = np.hypot(tx, ty)
    far, near = dist - (lu + lf), abs(lu - lf) - dist
    stretched, folded = np.abs(far) <= tol, ~(np.abs(far) <= tol) & (np.abs(near) <= tol)
    # clipped beyond the boundary (the arm points at the target); up is phi3 - delta for front
    cd = np.clip(0.5 * (dist * dist - lu * lu - lf * lf) / (lu * lf), -1.0, 1.0)   # rho3 = lu lf folded in
    back = (g.front * g.up * _BACK).reshape((2,) + (1,) * (cd.ndim - 1))
    th3 = _root_pair(k["phi3_cs"], cd, back * np.sqrt((1.0 - cd) * (1.0 + cd)), back * np.arccos(cd))
    u, f = g.upper, g.fore
    ax = u[0] + f[0] * th3.c - f[1] * th3.s
    ay = u[1] + f[0] * th3.s + f[1] * th3.c
    txe, tye = tx[..., None, :], ty[..., None, :]
    at_axis = dist <= tol
    q2 = _Angle.atan2(ax * tye - ay * txe, ax * txe + ay * tye).put(at_axis[..., None, :], free2)
    return th3, q2, dict(gap=np.maximum(far, near), far=far > near, dist=dist, stretched=stretched,
                         folded=folded, q2_free=at_axis)


def _cdot(x, k):
    """x . k for component arrays x and a constant vector k (or y . x for component arrays)."""
    return x[0] * k[0] + x[1] * k[1] + x[2] * k[2]


def _ccross(k, x):
    """k x x for component arrays or constant vectors."""
    return (k[1] * x[2] - k[2] * x[1], k[2] * x[0] - k[0] * x[2], k[0] * x[1] - k[1] * x[0])


def _parts(k, x):
    """x split for turns about the constant unit axis k: Rot(k, t) x = cos t P + sin t Q + Z."""
    m = _cdot(x, k)
    Z = (m * k[0], m * k[1], m * k[2])
    return (x[0] - Z[0], x[1] - Z[1], x[2] - Z[2]), _ccross(k, x), Z


def _ccombo(c, s, P, Q, Z):
    """c P + s Q + Z: a vector, split by :func:`_parts`, turned by the angle (c, s)."""
    return tuple(c * P[i] + s * Q[i] + Z[i] for i in range(3))


def _cturn(k, c, s, x):
    """x turned about the constant unit axis k by the angle (cos c, sin s); x split at its own
    (smaller) shape, the parts combined at the angle's."""
    return _ccombo(c, s, *_parts(k, x))


def _turn_between(b, a, x, y):
    """The turn (an _Angle) about the constant unit axis h = x X y that takes a onto b (component
    arrays): b's angle about h less a's, each an atan2 of the vector's own components across h
    (exact to the vectors' rounding when both lie nearly along h; (h x a) . b and (a - (a . h) h) . b,
    products of two short projections, would lose their digits there)."""
    return _Angle.atan2(_cdot(b, y), _cdot(b, x)).minus(_Angle.atan2(_cdot(a, y), _cdot(a, x)))


def _cnorm(x):
    return np.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])


def _rotate(R, v):
    """R v for the chunk's rotations R (3 x 3 nested component arrays, (Nc,)) and a constant v."""
    return tuple(_cdot(R[i], v) for i in range(3))


def _arm_then_wrist(g, R, q1, tx, ty, free, Q, d):
    """Spherical wrist: joints 2, 3, then q5, q4, q6 into Q; returns the slots' (arm reached, wrist
    turns, wrist singular, wrist at its edge), each broadcasting to (2, 2, 2, Nc)."""
    k = g.k
    h = g.h
    th3, q2, el = _elbow(g, tx, ty, free[1])        # (2 shoulder, 2 elbow, Nc)
    d["elbow_gap"][:], d["elbow_far"][:], d["plane_distance"][:] = el["gap"].T, el["far"].T, el["dist"].T
    d["stretched"][:], d["folded"][:], d["q2_free"][:] = el["stretched"].T, el["folded"].T, el["q2_free"].T
    psi = q2.plus(th3)
    # W h6 and W x6 with W = (R1 R2 R3)^T R R0^T: the target's axis 6 (and x6) turned back by q1, psi
    g6, gx = _rotate(R, k["h6_tool"]), _rotate(R, k["x6_tool"])                 # (Nc,)
    u6, ux = _cturn(h[0], q1.c, -q1.s, g6), _cturn(h[0], q1.c, -q1.s, gx)      # (2, Nc)
    w6 = _cturn(h[1], psi.c, -psi.s, _pair(u6))                                # (2, 2, Nc)
    wx = _cturn(h[1], psi.c, -psi.s, _pair(ux))
    h4 = h[3]
    q5, wrist_ok, edge = _q5(g, h4, w6)                                        # (2, 2, 2 wrist, Nc)
    # a = Rot(h5, q5) h6; q4 turns a onto W h6 about h4
    a = _ccombo(q5.c, q5.s, k["P5"], k["Q5"], k["Z5"])
    sing = _cnorm(_ccross(h4, a)) < _SINGULAR
    q4 = _turn_between(_pair(w6), a, k["xm"], k["ym"]).put(sing, free[3])
    # q6 from what is left: Rot(h6, q6) x6 = R5^T R4^T W x6
    y = _cturn(h[4], q5.c, -q5.s, _cturn(h4, q4.c, -q4.s, _pair(wx)))
    Q[1] = q2.t[..., None, :]
    Q[2] = g.s3 * th3.t[..., None, :]
    Q[3], Q[4], Q[5] = q4.t, q5.t, np.arctan2(_cdot(y, k["y6"]), _cdot(y, k["x6"]))
    return (el["gap"] <= g.tol)[:, None, None], wrist_ok[..., None, :], sing, edge[..., None, :]


def _parallel_wrist(g, R, q1, free, root=None):
    """Three parallel axes, the wrist for the shoulder angles q1 (an _Angle (K, Nc)): q5's roots (K, 2 wrist, Nc)
    with (wrist turns, at its edge) (K, Nc), q6 (K, 2, Nc) with whether it is free there (took ``free``'s
    value), and theta_of(q6): theta = q2 + s3 q3 + s4 q4 (K, 2, Nc) as an _Angle. ``root`` (0 noflip, 1 flip):
    that root of q5 alone (a wrist axis of length 1 in its place)."""
    k = g.k
    h = g.h
    h1, h6 = h[0], h[5]
    # axis 2 at q1 (2, Nc), and the target's axis 6
    g2 = _ccombo(q1.c, q1.s, *k["T12"])
    g6 = _rotate(R, k["h6_tool"])
    m = tuple(g.s4 * x for x in g2)      # against s4 h2, axis 4's way (see _constants)
    q5, wrist_ok, edge = _q5(g, m, g6)                                        # (2 shoulder, 2 wrist, Nc)
    if root is not None:
        q5 = _Angle(q5.t[:, root:root + 1], q5.c[:, root:root + 1], q5.s[:, root:root + 1])
    # q6 turns a = R0 R^T h2(q1) onto b = Rot(h5, -q5) h2 about h6; M = R R0^T
    R0 = g.R0
    M = [[_cdot(R[i], R0[j]) for j in range(3)] for i in range(3)]
    a = _pair(tuple(M[0][i] * g2[0] + M[1][i] * g2[1] + M[2][i] * g2[2] for i in range(3)))   # (2, 1, Nc)
    b = _ccombo(q5.c, -q5.s, *k["T52"])                                      # (2, 2, Nc)
    sing = _cnorm(_ccross(h6, b)) < _SINGULAR
    q6 = _turn_between(b, a, k["x6"], k["y6"])
    q6 = q6.put(sing, free[5])

    def theta_of(q6):
        """theta = q2 + s3 q3 + s4 q4 for q6: Rot(h2, theta) ex = R1^T R R0^T R6^T R5^T ex."""
        y = _cturn(h6, q6.c, -q6.s, _ccombo(q5.c, -q5.s, *k["T5x"]))
        y = tuple(_cdot(M[i], y) for i in range(3))                          # R R0^T y
        y = _cturn(h1, q1.c[:, None], -q1.s[:, None], y)
        return _Angle.atan2(_cdot(y, g.ey), _cdot(y, g.ex))                 # (2 shoulder, 2 wrist, Nc)

    return q5, wrist_ok, edge, q6, sing, theta_of


def _wrist_then_arm(g, R, q1, tx, ty, free, Q, d):
    """Three parallel axes: q5, q6, theta = q2 + q3 + q4, then joints 2 and 3, into Q; returns the
    slots' (arm reached, wrist turns, q6 free, wrist at its edge), each broadcasting to (2, 2, 2, Nc)."""
    q5, wrist_ok, edge, q6, sing, theta_of = _parallel_wrist(g, R, q1, free)

    def elbow(theta):
        """The planar arm reaching axis 4: the wrist point less the hand, turned by theta."""
        px = tx[:, None] - (hx * theta.c - hy * theta.s)
        py = ty[:, None] - (hx * theta.s + hy * theta.c)
        return _elbow(g, px, py, free[1])             # (2 shoulder, 2 wrist, 2 elbow, Nc)

    hx, hy = g.hand
    theta = theta_of(q6)
    th3, q2, el = elbow(theta)
    short = sing & (el["gap"] > g.tol)
    if short.any():    # a free q6 the arm cannot reach with: turn it to one it can (rare: batched as a whole)
        theta, q6 = _reaching_free_q6(g, tx[:, None], ty[:, None], theta, q6, short, theta_of)
        th3, q2, el = elbow(theta)
        moved = short.reshape(4, -1)
        d["q6_moved"][:] = np.where(moved.any(0), q6.t.reshape(4, -1)[moved.argmax(0), np.arange(moved.shape[1])],
                                    np.nan)
    # per shoulder root, the elbow diagnostics of the wrist root that comes nearer (both are in the slots)
    first = el["gap"][:, 0] <= el["gap"][:, 1]
    take = lambda x: np.where(first, x[:, 0], x[:, 1]).T  # noqa: E731
    d["elbow_gap"][:], d["elbow_far"][:], d["plane_distance"][:] = take(el["gap"]), take(el["far"]), take(el["dist"])
    d["stretched"][:], d["folded"][:] = el["stretched"].any(1).T, el["folded"].any(1).T
    d["q2_free"][:] = el["q2_free"].any(1).T
    Q[1] = q2.t.swapaxes(1, 2)          # (2 shoulder, 2 elbow, 2 wrist, Nc)
    Q[2] = g.s3 * th3.t.swapaxes(1, 2)
    Q[3] = g.s4 * (theta.t[..., None, :] - q2.t - th3.t).swapaxes(1, 2)
    Q[4], Q[5] = q5.t[:, None], q6.t[:, None]
    return (el["gap"] <= g.tol)[:, None], wrist_ok[:, None, None], sing[:, None], edge[:, None, None]
