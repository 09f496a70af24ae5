"""The result of an IK call: :class:`IKSolutions`, every candidate with its validity and why."""

from __future__ import annotations

import math

import numpy as np

from .._batch import chunks
from ..errors import InputError
from ._input import joint_array
from .forward import fk, tool_position
from .inverse_analytic import TWO_PI, _wrap1, wrap_inplace
from .inverse_lm import arm_size, rotation_vector
from .inverse_numeric import NumericDiagnostics, NumericSearch
from .inverse_reasons import notes, reasons


def _readonly(a):
    """A read-only view of ``a`` (the caller's own array stays writeable); ``a`` itself if it is a
    read-only array already."""
    if type(a) is np.ndarray and not a.flags.writeable:
        return a
    v = np.asarray(a).view()
    v.setflags(write=False)
    return v


def finite_valid(valid, q, residual=None):
    """``valid`` (..., k) where the slot's joint vector ``q`` (..., k, n) and, if given, its residual
    (..., k) are finite; False elsewhere. An infinite or NaN residual is never a solution.

    With finite ``q`` the residual is finite too (a robot's lengths are at most ``MODEL_BOUND``), so
    :class:`IKSolutions` checks ``q`` alone and computes no forward kinematics for it.
    """
    ok = np.asarray(valid, dtype=bool) & np.all(np.isfinite(q), axis=-1)
    if residual is not None:
        ok &= np.isfinite(residual)
    return ok


class LimitBounds:
    """A robot's joint limits as the angle rule reads them (:func:`limit_bounds`): each limit widened
    by 1e-12 of it (or of 1), the rounding of the IK's arithmetic.

    ``lo``, ``hi`` (n,) and ``revolute`` (n,) bool for the batched rule. For the plain one,
    ``tiled(k)``: lists of k n Python values (k joint vectors one after the other) of

    * ``lo``, ``hi``, ``revolute``;
    * ``keep_lo``, ``keep_hi``: a value x with keep_lo <= x <= keep_hi is its own answer (inside the
      limits and, for an angle, in (-pi + ROUNDING, pi]: the turn k = 0); the limits, narrowed to
      [next float above -pi + ROUNDING, pi] for a revolute joint;
    * ``inner``: revolute joints whose limits lie inside (-pi, pi) with room to spare, so that no turn
      brings an angle w in (-pi, pi] inside (w + 2 pi > pi, w - 2 pi <= -pi): such a w stays.
    """

    __slots__ = ("lo", "hi", "revolute", "_plain", "_tiled")

    def __init__(self, limits, revolute):
        lim = np.asarray(limits, dtype=float)
        slack = 1e-12 * np.maximum(1.0, np.where(np.isfinite(lim), np.abs(lim), 0.0))
        lo, hi = lim[:, 0] - slack[:, 0], lim[:, 1] + slack[:, 1]
        rev = np.asarray(revolute, dtype=bool)
        self.lo, self.hi, self.revolute = _readonly(lo), _readonly(hi), _readonly(rev)
        keep_lo = np.where(rev, np.maximum(lo, np.nextafter(-math.pi + ROUNDING, 0.0)), lo)
        keep_hi = np.where(rev, np.minimum(hi, math.pi), hi)
        inner = rev & (lo > -math.pi + 1e-9) & (hi < math.pi - 1e-9)
        self._plain = [a.tolist() for a in (lo, hi, rev, keep_lo, keep_hi, inner)]
        self._tiled = {}

    def tiled(self, k):
        """``(lo, hi, revolute, keep_lo, keep_hi, inner)`` for k joint vectors, lists of k n values."""
        if k not in self._tiled:
            self._tiled[k] = tuple(a * k for a in self._plain)
        return self._tiled[k]


def limit_bounds(robot) -> LimitBounds:
    """``robot``'s :class:`LimitBounds`, worked out once and kept with the robot, as its cached
    properties are (a Robot never changes; its ``__hash__`` compares whole tables, too slow a key)."""
    b = robot.__dict__.get("_limit_bounds")
    if b is None:
        b = robot.__dict__["_limit_bounds"] = LimitBounds(robot.joint_limits, robot.revolute)
    return b


#: An angle this close (rad, some 20 ulps of pi) above -pi is -pi to the rounding of the IK's arithmetic, so
#: the angle rule takes it as pi: a half turn that the closed forms find as pi - 4e-16 or as -pi + 4e-16, by
#: the rounding, reads 180 deg, not -180 deg (and stays in (-pi, pi]).
ROUNDING = 1e-14


def _angle_rule(q, lo, hi, revolute):
    """``(q, inside)`` for joint vectors q (m, n) by the one angle rule (see ``IKSolutions._limited``):
    the reference, batched; :func:`angle_rule_few` gives the same numbers in plain floats."""
    # w in (-pi, pi] (to the rounding: (-pi + ROUNDING, pi]); the turns k with w + 2 pi k inside are
    # kmin..kmax; |w + 2 pi k| grows with |k|, so the one nearest 0 is k = 0 clipped to them (none inside: w)
    finite = np.isfinite(q)
    w = wrap_inplace(np.where(finite, q, 0.0))
    w = np.where(w <= -math.pi + ROUNDING, math.pi, w)
    kmin, kmax = np.ceil((lo - w) / TWO_PI), np.floor((hi - w) / TWO_PI)
    k = np.where(kmin <= kmax, np.clip(0.0, kmin, kmax), 0.0)
    q = np.where(revolute & finite, w + TWO_PI * k, q)
    return q, np.all((q >= lo) & (q <= hi), axis=-1)      # False for NaN


#: Up to this many joint values (k slots x n joints of one target) the angle rule runs in plain
#: floats: numpy's per-call overhead (about 1 us an operation) would be most of the cost.
FEW = 96


def angle_rule_few(q, b: LimitBounds):
    """:func:`_angle_rule` for a few joint vectors in plain Python floats: ``q`` a list of k n floats
    (the k vectors one after the other). Returns ``(q, inside)``: the same list where no value moves
    (the usual case), else a new one; and a list of k bools."""
    n = len(b.lo)
    k = len(q) // n
    lo, hi, rev, keep_lo, keep_hi, inner = b.tiled(k)
    # the values that are not their own answer (in their limits and, for an angle, in (-pi, pi]; NaN is not)
    others = [i for i, x in enumerate(q) if not keep_lo[i] <= x <= keep_hi[i]]
    if not others:
        return q, [True] * k
    out, moved = set(), q      # the vectors with a value outside its limits; q with the values moved
    for i in others:
        x = q[i]
        if rev[i] and not (inner[i] and -math.pi + ROUNDING < x <= math.pi):   # (an inner joint's w stays)
            x = _turn_inside(x, lo[i], hi[i])
            if x != q[i]:
                moved = list(q) if moved is q else moved
                moved[i] = x
        if not lo[i] <= x <= hi[i]:      # (True for NaN)
            out.add(i // n)
    return moved, [j not in out for j in range(k)]


def _turn_inside(x, lo, hi):
    """One angle by the rule of :func:`_angle_rule`, plain floats: of x's turns w + 2 pi k (w the one in
    (-pi, pi], to the rounding) the one inside [lo, hi] nearest 0, or w when none is; x itself if not finite."""
    if not math.isfinite(x):
        return x
    w = _wrap1(x)           # the same bits as wrap_inplace (tests/test_ik_limits.py)
    if w <= -math.pi + ROUNDING:
        w = math.pi
    if lo <= w <= hi:
        return w
    if w < lo:       # the smallest turn up that reaches lo, if it is not past hi (kmin >= 0)
        k = math.ceil((lo - w) / TWO_PI)
        none = hi < math.inf and math.floor((hi - w) / TWO_PI) < k
    else:            # the smallest turn down to hi, if it is not below lo (kmax <= 0)
        k = math.floor((hi - w) / TWO_PI)
        none = lo > -math.inf and math.ceil((lo - w) / TWO_PI) > k
    return w if none else w + TWO_PI * k


class IKSolutions:
    """The joint solutions of an inverse kinematics problem, for one target or a batch.

    Attributes
    ----------
    q : ndarray, shape (..., k, n)
        Candidate joint vectors, one per branch (rad for revolute joints, m for prismatic ones).
        Angles follow the one rule of docs/conventions.md ("Angles"): the turn of the angle
        (q + 2 pi k) inside the joint's limits nearest 0, and where no turn is inside, the one
        in (-pi, pi] (so (-pi, pi] for a joint without limits, or whose limits contain it).
        Never NaN: a slot that does not reach the target holds the closest configuration the
        method found. For the closed form that is the exact solution for the *nearest reachable
        point* (an out-of-reach target gets the arm stretched, or folded, towards it): where no slot
        reaches a target out of reach, each slot holds its branch's nearest configuration (a 6R pose:
        the wrist point as near as the arm puts it, then the orientation as near as the wrist turns,
        the target's for a right-angle wrist; a pitch arm: the held point as near; the least of the
        slots' ``error`` is ``distance``; docs/conventions.md); for the numeric solver it is the
        start's end point with the lowest residual.
    valid : ndarray of bool, shape (..., k)
        Which slots are solutions the robot can take: they reach the target **and** lie within
        the joint limits (``reaches & within_limits``), as ``kinedyn ik`` marks them ("yes";
        "no (limits)" for one that reaches but is outside). Never True for a slot whose angles
        or residual are not finite.
    reaches : ndarray of bool, shape (..., k)
        Which slots put the tool on the target, whatever the joint limits.
    within_limits : ndarray of bool, shape (..., k)
        Which slots' ``q`` lie inside the joint limits (to 1e-12; all True without limits),
        whether or not they reach the target. ``.with_limits(robot)`` judges by another robot's.
    branches : tuple of k str
        Slot labels. Closed form: ``("front-up", "front-down", "back-up", "back-down")``;
        numeric: ``("solution 1", ...)``, distinct solutions first, numbered by one rule whatever the
        starts (:func:`~.inverse_numeric_solutions.numbered`: within the limits first, then by q1, q2, ...).

        With S the shoulder point (where the waist axis w1 meets the shoulder axis w2, both in
        their current pose) and n = w1 x w2 the normal of the plane through both axes (the labels
        do not depend on which way joint 2's axis was described; docs/conventions.md):

        * **front**: the tool point lies on the side of axis 1 that the arm reaches to at q = 0
          (that side turned with q1: the arm facing the target as it faces its zero pose's hand);
          for an arm that stands upright at q = 0 (its shoulder-hand line within 20 deg of axis 1,
          as the report's), the side its base frame's x axis points to (where that lies along w2:
          the side of the plane that n points to with w2 turned the way the tool point is offset
          along it, as described where there is no such offset). **back**: the
          other side (the waist swung half a turn, the arm leaning over). For the report's arm the
          front branch is its theta1 = atan2(y, x).
        * **up**: in the arm's plane (perpendicular to w2) the elbow axis lies above the line
          from the shoulder to the tool point, "above" meaning against gravity as the arm stands
          (towards +w1, or -w1 where w1 points down: ``robot.T_world_upright``); **down**: below it.
          Equivalently (u x f) . w2 and (p - S) . n have opposite signs (for +w1 up), u being the
          upper arm (shoulder to elbow axis) and f the forearm (elbow axis to tool point).

        Where two branches coincide (a flagged case) the labels follow the construction.

        Closed form for a tool pose of a 6R arm (spherical wrist after parallel axes 2 and 3, e.g.
        the PUMA 560 or a KUKA KR; or three parallel axes 2-4, e.g. a UR arm): eight slots, each arm
        branch followed by ``-noflip`` and ``-flip``, e.g. ``"front-up-noflip"``. The arm branch is
        that of the wrist point (wrist centre, or where axes 5 and 6 meet), with S a point of axis 1
        (and with a shoulder offset a1, front puts the shoulder between axis 1 and the wrist point;
        without one, front is the side of axis 1 the wrist point reaches to at q = 0, so that a UR's
        zero pose and its work pose (0, -90, 90, -90, -90, 0) deg are front; up bends the elbow as it
        is with the elbow above the line while the wrist is in front of the shoulder, kept where the
        wrist passes over it, so that a label stays one continuous shape);
        the two wrist solutions differ in q5, ``noflip`` being the one with ``q5 - phi`` in
        [-pi, 0], where phi is the q5 midway between them (0 for the PUMA, so its noflip has
        q5 <= 0). For the PUMA 560 these are the Robotics Toolbox's ``ikine_a`` configurations with
        front = "r", back = "l", up = "u", down = "d", noflip = "n", flip = "f". At a wrist
        singularity the pair coincide. With a shoulder offset some slots can be invalid while
        others are valid (the back branches reach less far).
        Redundant arm (more than 6 joints, a pose): one slot, ``("nearest",)``.
    reachable : ndarray of bool, shape (...,)
        Closed form: the target lies in the workspace (to within 1e-10 of the arm's size).
        Numeric: at least one solution was found (False means "not found", see ``reason``).
    reason : str (single target) or ndarray of str, shape (...,)
        "" when there is nothing to report; otherwise e.g. "out of reach by 0.123 m: ...",
        "on the workspace boundary: arm stretched, elbow branches coincide", "on the waist axis:
        q1 is free, set to 0", or why the numeric solver failed.
    note : str or ndarray of str
        Not a problem but worth saying: how the numeric search ended, or that the arm is redundant.
    search : NumericSearch or None
        Numeric: the search's numbers (starts, rounds, distinct solutions, whether the last round
        found nothing new, redundant arm); None for a closed form.
    boundary : ndarray of bool, shape (...,)
        The target is on the workspace boundary (stretched or folded arm, or the cylinder that a
        shoulder offset leaves around the waist axis): two branches coincide. Reachable targets
        only (an unreachable one is reported as such). Closed form only.
    waist_axis : ndarray of bool, shape (...,)
        The target (if unreachable: its nearest reachable point) is on the waist axis: q1 is free
        and was set to ``q0``'s q1, or 0. Closed form only.
    error : ndarray, shape (..., k)
        Distance (m) from the tool point at each ``q`` (by :func:`fk`) to the target position;
        with the numeric solver's ``weights``, the weighted norm ``sqrt(sum w_i d_i^2)`` over x, y, z.
    orientation_error : ndarray, shape (..., k), or None
        For pose targets, the angle (rad) between the tool frame at each ``q`` and the target; with
        ``weights``, the weighted norm of the rotation vector of ``R_target R^T`` over rx, ry, rz.
    distance : ndarray, shape (...,), or None
        Closed form: distance (m) from the target to the reachable workspace (0 if reachable).
    method : str
        "analytic" or "numeric".
    target : ndarray, shape (..., 3) or (..., 4, 4)
        The target as given (world frame).
    """

    __slots__ = ("branches", "reachable", "boundary", "waist_axis", "method", "target",
                 "_q", "_reaches", "_robot", "_bounds", "_diag", "_dropped", "_cache")

    def __init__(self, *, q, valid, branches, reachable, boundary, waist_axis, method, target, robot,
                 diag, dropped=None, bounds=None, limited=None):
        # ``valid`` here is the solver's verdict (the slot reaches the target); the joint limits
        # (``bounds``, a LimitBounds, default the robot's own) are applied on first use of q / valid,
        # unless the caller did (``limited``: read-only (q, within_limits, valid) by the robot's own
        # limits, as ``_limited`` gives them, for a finite q; the one-pose closed form applies the rule in
        # plain floats).
        s = object.__setattr__
        q = np.asarray(q, dtype=float)
        if limited is None and not math.isfinite(q.sum()):  # a NaN or inf somewhere (one pass): slot by slot
            # A slot whose angles (so its residual) are not finite is never a solution, whatever
            # the solver said.
            valid = finite_valid(valid, q)
        s(self, "_q", q)
        s(self, "_reaches", _readonly(valid))
        s(self, "branches", tuple(branches))
        s(self, "reachable", _readonly(reachable))
        s(self, "boundary", _readonly(boundary))
        s(self, "waist_axis", _readonly(waist_axis))
        s(self, "method", method)
        s(self, "target", _readonly(target))
        s(self, "_robot", robot)
        s(self, "_bounds", bounds)  # LimitBounds or None: the robot's
        s(self, "_diag", diag)  # the solver's diagnostics (a frozen dataclass, one per method)
        s(self, "_dropped", dropped)  # (N,) where the solver's own limits left no solution, or None
        s(self, "_cache", {} if limited is None else {"limited": limited})

    def __setattr__(self, name, value):
        raise AttributeError("IKSolutions is immutable")

    # -- the joint limits, applied on first use ------------------------------------------------
    def _limited(self):
        """``(q, within_limits)`` by the one angle rule (docs/conventions.md, "Angles"): each
        revolute angle is the turn of it (q + 2 pi k) inside the joint's limits nearest 0, and where
        no turn is inside, the one in (-pi, pi]; a value on a limit counts as inside to 1e-12 (of
        the limit, or of 1), the rounding of the IK's arithmetic."""
        c = self._cache
        if "limited" not in c:
            q = self._q
            b = limit_bounds(self._robot) if self._bounds is None else self._bounds
            if q.size <= FEW:      # one target: the same rule in plain floats
                flat = q.ravel().tolist()
                out, inside = angle_rule_few(flat, b)
                q = q if out is flat else np.array(out).reshape(q.shape)
                inside = np.array(inside).reshape(q.shape[:-1])
            else:
                n = q.shape[-1]
                rows = q.reshape(-1, n)
                out, inside = np.empty(rows.shape), np.empty(rows.shape[0], bool)
                for s in chunks(rows.shape[0], width=n):   # in chunks: the temporaries stay in cache
                    out[s], inside[s] = _angle_rule(rows[s], b.lo, b.hi, b.revolute)
                q, inside = out.reshape(q.shape), inside.reshape(q.shape[:-1])
            c["limited"] = (_readonly(q), _readonly(inside), _readonly(self._reaches & inside))
        return c["limited"]

    @property
    def q(self) -> np.ndarray:
        """Joint vectors (..., k, n): rad for revolute joints, m for prismatic ones; angles by the
        one rule (the turn inside the joint limits nearest 0, else in (-pi, pi])."""
        return self._limited()[0]

    @property
    def reaches(self) -> np.ndarray:
        """(..., k) bool: the slot puts the tool on the target, whatever the joint limits."""
        return self._reaches

    @property
    def within_limits(self) -> np.ndarray:
        """(..., k) bool: every joint of the slot's ``q`` is inside its limits (True for a robot
        without limits), whether or not the slot reaches the target."""
        return self._limited()[1]

    @property
    def valid(self) -> np.ndarray:
        """(..., k) bool: the slot is a solution the robot can take, ``reaches & within_limits``."""
        return self._limited()[2]

    # -- derived, computed on first use --------------------------------------------------------
    @property
    def batch_shape(self) -> tuple:
        """Shape of the batch of targets, ``()`` for a single target."""
        return self._q.shape[:-2]

    @property
    def _pose(self) -> bool:
        return self.target.shape[len(self.batch_shape):] == (4, 4)

    @property
    def _root_weights(self) -> np.ndarray:
        """``sqrt`` of the numeric solver's pose weights (x, y, z, rx, ry, rz), all 1 without them."""
        w = getattr(self._diag, "weights", None)
        return np.ones(6) if w is None else np.sqrt(np.pad(w, (0, 6 - len(w))))

    def _finite_q(self):
        """``(finite (..., k), q)``: which slots have finite angles, and q with the others zeroed (their
        residuals are reported as inf)."""
        finite = np.all(np.isfinite(self.q), axis=-1)
        return finite, (self.q if finite.all() else np.where(finite[..., None], self.q, 0.0))

    @property
    def error(self) -> np.ndarray:
        if "error" not in self._cache:
            tp = self.target[..., :3, 3] if self._pose else self.target
            finite, q = self._finite_q()
            p = tool_position(self._robot, q)
            err = np.where(finite, np.linalg.norm((p - tp[..., None, :]) * self._root_weights[:3], axis=-1), np.inf)
            self._cache["error"] = _readonly(err)
        return self._cache["error"]

    @property
    def distance(self):
        """Closed form: distance (m) from each target to the reachable workspace, shape (...,), 0
        when reachable (the number the ``reason`` quotes). Numeric: None (not known exactly)."""
        if isinstance(self._diag, NumericDiagnostics):
            return None
        return _readonly(np.asarray(self._diag.distance).reshape(self.batch_shape))

    @property
    def orientation_error(self):
        if not self._pose:
            return None
        if "oerror" not in self._cache:
            finite, q = self._finite_q()
            R = fk(self._robot, q)[..., :3, :3]
            Rt = self.target[..., None, :3, :3]
            rv = rotation_vector(Rt @ np.swapaxes(R, -1, -2)) * self._root_weights[3:]
            self._cache["oerror"] = _readonly(np.where(finite, np.linalg.norm(rv, axis=-1), np.inf))
        return self._cache["oerror"]

    @property
    def reason(self):
        if "reason" not in self._cache:
            # where the joint limits leave no solution of those that reach the target
            dropped = np.any(self._reaches, -1) & ~np.any(self.valid, -1)
            if self._dropped is not None:
                dropped = dropped | np.reshape(self._dropped, dropped.shape)
            r = reasons(self._diag, self.batch_shape, dropped if dropped.any() else None)
            self._cache["reason"] = str(r[()]) if r.ndim == 0 else _readonly(r)
        return self._cache["reason"]

    @property
    def note(self):
        """What the solver says that is not a problem, "" if nothing: the numeric solver's search
        (how many starts, and whether the last round found nothing new, so the list is complete as
        far as a search can tell), or that the arm is redundant and this is one solution of a
        continuum. str for a single target, else an array of str, shape (...,)."""
        if "note" not in self._cache:
            r = notes(self._diag, self.batch_shape)
            self._cache["note"] = str(r[()]) if r.ndim == 0 else _readonly(r)
        return self._cache["note"]

    @property
    def search(self):
        """How the numeric search went (:class:`~kinedyn.kinematics.inverse_numeric.NumericSearch`:
        starts run, rounds, starts in the last round, distinct solutions found, whether the last
        round found nothing new, whether the arm is redundant; arrays of the batch shape), or None
        for a closed form."""
        d = self._diag
        if not isinstance(d, NumericDiagnostics):
            return None
        shape = self.batch_shape
        arr = lambda a: _readonly(np.reshape(a, shape))  # noqa: E731
        return NumericSearch(starts=arr(d.starts), rounds=arr(d.rounds), last_round=arr(d.last_round),
                             solutions=arr(d.solutions), complete=arr(d.exhausted), redundant=d.redundant)

    # -- picking solutions ---------------------------------------------------------------------
    def branch(self, label: str):
        """One branch's slot: ``(q (..., n), valid (...,))``. ``label`` may be a textbook alias
        (``elbow-up``, see :data:`~kinedyn.kinematics.inverse_analytic.BRANCH_ALIASES`)."""
        from .inverse_analytic import canonical_branch

        label = canonical_branch(label)
        if label not in self.branches:
            raise InputError(f"label must be one of {self.branches}, got {label!r}")
        i = self.branches.index(label)
        return self.q[..., i, :], self.valid[..., i]

    def nearest(self, q_ref, unwrap: bool = False):
        """The valid solution nearest ``q_ref`` by wrapped joint distance.

        Parameters
        ----------
        q_ref : array_like, shape (..., n)
            Reference joint vector(s), broadcast against the batch of targets.
        unwrap : bool
            If True, revolute angles are returned as ``q_ref + wrap(q - q_ref)`` (continuous with
            ``q_ref``, possibly outside (-pi, pi]), which keeps a path free of 2 pi jumps.

        Returns
        -------
        q : ndarray, shape (..., n)
        valid : ndarray of bool, shape (...,)
            False where no slot is valid (q is then slot 0, the best attempt).
        """
        rev = self._robot.revolute
        L = arm_size(self._robot)
        q_ref = joint_array(self._robot, q_ref, "q_ref")
        try:
            shape = np.broadcast_shapes(q_ref.shape[:-1], self.batch_shape)
        except ValueError:
            raise InputError(f"q_ref must broadcast against the batch of targets {self.batch_shape}, "
                             f"got shape {q_ref.shape}") from None
        diff = self.q - q_ref[..., None, :]
        diff = np.where(rev, wrap_inplace(np.array(diff)), diff / L)
        dist = np.einsum("...i,...i->...", diff, diff)
        dist = np.where(self.valid, dist, np.inf)
        idx = np.argmin(dist, axis=-1)
        idx = np.where(np.any(self.valid, axis=-1), idx, 0)
        idx = np.broadcast_to(idx, shape)
        qb = np.broadcast_to(self.q, shape + self.q.shape[-2:])
        q = np.take_along_axis(qb, idx[..., None, None], axis=-2)[..., 0, :]
        valid = np.take_along_axis(np.broadcast_to(self.valid, shape + self.valid.shape[-1:]),
                                   idx[..., None], axis=-1)[..., 0]
        if unwrap:
            qr = np.broadcast_to(q_ref, q.shape)
            q = np.where(rev, qr + wrap_inplace(q - qr), q)
        return q, valid

    def with_limits(self, robot) -> IKSolutions:
        """The same solutions judged by ``robot``'s joint limits (a robot with the same joints, e.g.
        the solved one with tighter limits): ``q``, ``within_limits`` and ``valid`` follow them,
        ``reaches`` and ``reachable`` (the geometry) do not change; ``reason`` notes when no
        solution is left."""
        if getattr(robot, "dof", None) != self._q.shape[-1]:
            raise InputError(f"robot must have {self._q.shape[-1]} joints like the solved one, "
                             f"got {getattr(robot, 'dof', robot)!r}")
        return IKSolutions(q=self._q, valid=self._reaches, branches=self.branches, reachable=self.reachable,
                           boundary=self.boundary, waist_axis=self.waist_axis, method=self.method,
                           target=self.target, robot=self._robot, diag=self._diag, dropped=self._dropped,
                           bounds=limit_bounds(robot))

    @property
    def solutions(self) -> list:
        """``[(label, q (n,)), ...]`` of the valid solutions (single target only)."""
        if self.batch_shape != ():
            raise InputError(f"solutions is defined for a single target; this holds a batch of shape "
                             f"{self.batch_shape} (index q and valid instead)")
        return [(lab, self.q[i]) for i, lab in enumerate(self.branches) if self.valid[i]]

    def __len__(self):
        return len(self.branches)

    # -- display -------------------------------------------------------------------------------
    def _verdicts(self):
        """Per slot of a single target, the word ``kinedyn ik`` prints: yes, no (limits), no."""
        return ["yes" if v else ("no (limits)" if r else "no")
                for v, r in zip(self.valid.tolist(), self._reaches.tolist(), strict=True)]

    def _head(self) -> str:
        """One line: method, target, joints, branches, how many valid (and outside the limits)."""
        n = self._q.shape[-1]
        if self.batch_shape != ():
            total = int(np.prod(self.batch_shape))
            parts = [f"{int(np.count_nonzero(self.reachable))} reachable",
                     f"{int(np.count_nonzero(np.any(self.valid, -1)))} with a valid solution"]
            if np.any(self.boundary):
                parts.append(f"{int(np.count_nonzero(self.boundary))} on the boundary")
            if np.any(self.waist_axis):
                parts.append(f"{int(np.count_nonzero(self.waist_axis))} on the waist axis")
            return (f"IK ({self._method_text}) for {total} targets, batch shape {self.batch_shape}, {n} joints, "
                    f"{len(self.branches)} slots each: " + ", ".join(parts))
        tgt = self.target[:3, 3] if self._pose else self.target
        nv = int(np.count_nonzero(self.valid))
        out = int(np.count_nonzero(self._reaches & ~self.valid))
        return (f"IK ({self._method_text}) for target ({', '.join(f'{x:.6g}' for x in tgt)}) m"
                f"{' (pose)' if self._pose else ''}, {n} joints: {nv} valid solution{'s' if nv != 1 else ''}"
                f" of {len(self.branches)} slot{'s' if len(self.branches) != 1 else ''}"
                + (f", {out} outside the joint limits" if out else ""))

    @property
    def _method_text(self) -> str:
        """The method as ``kinedyn ik`` says it: "closed form" or "numeric"."""
        return "closed form" if self.method == "analytic" else self.method

    def _rows(self):
        err = self.error
        return [[lab, *(f"{round(float(x), 4) + 0.0:.4f}" for x in self.q[i]), f"{err[i]:.2e}", v]
                for i, (lab, v) in enumerate(zip(self.branches, self._verdicts(), strict=True))]

    def _cols(self):
        return ["branch"] + [f"q{j + 1}" for j in range(self._q.shape[-1])] + ["FK residual (m)", "valid"]

    def _footer(self) -> list:
        lines = ["joint units: rad" + ("" if np.all(self._robot.revolute) else " (m for prismatic)")]
        if self.reason:
            lines.append(f"reason: {self.reason}")
        if self.note:
            lines.append(f"note: {self.note}")
        return lines

    def __str__(self) -> str:
        """The heading line, and for a single target a table of every slot (as ``kinedyn ik``)."""
        from .._text import text_table

        if self.batch_shape != ():
            return self._head()
        n = self._q.shape[-1]
        lines = [self._head()] + text_table(self._cols(), self._rows(), left=(0, n + 2), indent="  ")
        return "\n".join(lines + ["  " + x for x in self._footer()])

    def __repr__(self) -> str:
        """One line: no arrays (``print(sol)`` shows the table)."""
        return f"<IKSolutions: {self._head()}>"

    def _repr_html_(self) -> str:
        from .._text import html_table

        if self.batch_shape != ():
            return html_table(None, [], caption=self._head())
        return html_table(self._cols(), self._rows(), caption=self._head(), left=(0, self._q.shape[-1] + 2),
                          notes=self._footer())
