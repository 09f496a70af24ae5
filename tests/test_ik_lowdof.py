"""Closed-form IK of 4- and 5-joint pitch arms (a waist, three parallel pitch axes, and a wrist roll):
a tool point with a pitch, or a full pose, on random arms of the family in both DH conventions.

Every solution is checked by forward kinematics, the pitch by its definition computed here from the
tool frame (independently of the solver's plane coordinates), and the original joint vector must be
among the solutions. Poses the arm cannot hold are refused with the closest pose, whose distance is
checked against a constrained minimisation (scipy) of the orientation error.
"""

import math

import numpy as np
import pytest
from scipy.optimize import minimize

import kinedyn as kd
from kinedyn import Frame, Link, Robot
from kinedyn.kinematics.forward import fk_frames
from kinedyn.kinematics.inverse_lowdof import rotation_angle
from kinedyn.transforms import rpy_to_matrix

PI = math.pi
LABELS = ("front-up", "front-down", "back-up", "back-down")


def wrapped(d):
    return np.abs((np.asarray(d) + PI) % (2 * PI) - PI)


def _sign(rng):
    return float(rng.choice([-1.0, 1.0]))


def pitch_arm(rng, convention, dof=4, tool="approach", reverse=True, base=True):
    """A random arm of the family: waist, three parallel pitch axes (each either way up), for 5
    joints a roll at right angles to them; random lengths, shoulder and lateral offsets, joint
    offsets, base, tool and joint directions.

    ``tool``: "approach" a tool whose z axis lies across the pitch axes (or, for 5 joints, along the
    roll axis), "offset" a tool point with the last frame's orientation (x is then the approach
    direction), "any" any tool frame, None no tool."""
    u = rng.uniform

    def length(lo=0.15, hi=0.5):
        return _sign(rng) * u(lo, hi)

    par = lambda: float(rng.choice([0.0, PI]))  # noqa: E731  (parallel, or parallel and reversed)
    off = lambda: u(-PI, PI)  # noqa: E731
    if convention == "mdh":
        rows = [dict(alpha=u(-PI, PI) if base else 0.0, a=u(-0.2, 0.2) if base else 0.0, d=u(0.1, 0.4)),
                dict(alpha=_sign(rng) * PI / 2, a=u(-0.15, 0.15), d=u(-0.15, 0.15)),
                dict(alpha=par(), a=length(), d=u(-0.1, 0.1)),
                dict(alpha=par(), a=length(), d=u(-0.1, 0.1))]
        if dof == 5:
            rows.append(dict(alpha=_sign(rng) * PI / 2, a=u(-0.08, 0.08), d=u(0.0, 0.15)))
    else:
        rows = [dict(alpha=_sign(rng) * PI / 2, a=u(-0.15, 0.15), d=u(0.1, 0.4)),
                dict(alpha=par(), a=length(), d=u(-0.15, 0.15)),
                dict(alpha=par(), a=length(), d=u(-0.1, 0.1))]
        if dof == 4:
            rows.append(dict(alpha=par() if tool != "any" else u(-PI, PI), a=u(0.05, 0.15), d=u(-0.1, 0.1)))
        else:
            rows.append(dict(alpha=_sign(rng) * PI / 2, a=u(-0.08, 0.08), d=u(-0.1, 0.1)))
            rows.append(dict(alpha=par(), a=0.0, d=u(0.05, 0.15)))
    links = [Link(**r, offset=off(), direction=int(_sign(rng)) if reverse else 1) for r in rows]
    if tool is None:
        tf = None
    elif tool == "any":
        tf = Frame.from_xyz_rpy(u(-0.1, 0.1, 3), u(-PI, PI, 3))
    elif tool == "offset":
        tf = Frame.from_xyz_rpy((u(0.05, 0.15), 0.0, u(-0.05, 0.05)) if dof == 4 else (0.0, 0.0, u(0.03, 0.1)))
    else:  # the approach direction z: across the pitch axes, or along the roll axis
        if dof == 4:
            tf = Frame.from_xyz_rpy((u(0.05, 0.15), 0.0, u(-0.05, 0.05)), (0.0, _sign(rng) * PI / 2, off()))
        else:
            tf = Frame.from_xyz_rpy((0.0, 0.0, u(0.03, 0.1)), (0.0, 0.0, off()))
    bf = Frame.from_xyz_rpy(u(-0.3, 0.3, 3), (u(-0.3, 0.3), u(-0.3, 0.3), off())) if base else None
    return Robot(links, convention=convention, tool=tf, base=bf, name=f"pitch arm {dof} {convention}")


def axes(robot):
    """World waist axis of the robot: its direction pointing to world up (h1 . z >= 0) and a point."""
    F = fk_frames(robot, np.zeros(robot.dof))
    i = 1 if robot.convention == "mdh" else 0
    h1 = F[i, :3, 2]
    return (-h1 if h1[2] < 0 else h1), F[i, :3, 3]


def pitch_of(robot, T):
    """The pitch (rad) of the tool poses T (..., 4, 4) by its definition: the angle of the approach
    direction from the plane across the waist axis, towards world up, measured on the side of the
    tool point away from the waist axis."""
    g = robot.ik_geometry.lowdof
    a = T[..., :3, 2] if g.approach_axis == "z" else T[..., :3, 0]
    h1, o1 = axes(robot)
    up = a @ h1
    flat = a - up[..., None] * h1
    v = T[..., :3, 3] - o1
    out = np.sign(np.einsum("...i,...i->...", flat, v - (v @ h1)[..., None] * h1))
    return np.arctan2(up, out * np.linalg.norm(flat, axis=-1))


def contains(sol, q, atol=1e-7):
    good = sol.q[sol.valid]
    return bool(np.any(np.all(wrapped(good - q) < atol, axis=-1)))


CASES = [(c, t) for c in ("mdh", "dh") for t in ("approach", "offset")]


@pytest.mark.parametrize("convention,tool", CASES)
def test_pitch_random_arms(convention, tool):
    """Position + pitch on random 4-axis arms: the original q is among the solutions and every
    solution reaches the tool point (1e-9 m) at the pitch (1e-9 rad)."""
    rng = np.random.default_rng(7 + len(convention) + len(tool))
    checked = 0
    for _ in range(12):
        robot = pitch_arm(rng, convention, tool=tool)
        g = robot.ik_geometry.lowdof
        assert g is not None, robot.ik_geometry.why_not_lowdof
        assert g.approach_axis == ("z" if tool == "approach" else "x")
        q = rng.uniform(-PI, PI, (20, 4))
        T = kd.fk(robot, q)
        p, pitch = T[:, :3, 3], pitch_of(robot, T)
        sol = kd.ik(robot, p, pitch=pitch)
        assert sol.q.shape == (20, 4, 4) and sol.branches == LABELS and sol.method == "analytic"
        assert np.all(np.isfinite(sol.q))
        for i in range(20):
            assert sol.valid[i].any(), sol.reason[i]
            assert contains(_one(sol, i), q[i]), (q[i], sol.q[i], sol.valid[i])
            Ti = kd.fk(robot, sol.q[i][sol.valid[i]])
            assert np.max(np.linalg.norm(Ti[:, :3, 3] - p[i], axis=-1)) < 1e-9
            assert np.max(wrapped(pitch_of(robot, Ti) - pitch[i])) < 1e-9
            checked += int(sol.valid[i].sum())
        # the batch and one target at a time agree
        one = kd.ik(robot, p[3], pitch=float(pitch[3]))
        np.testing.assert_allclose(one.q, sol.q[3], atol=1e-12)
    assert checked > 12 * 20 * 2   # most targets have all four solutions


class _one:
    """One target of a batched result, as ``contains`` reads it."""

    def __init__(self, sol, i):
        self.q, self.valid = sol.q[i], sol.valid[i]


def test_pitch_labels_follow_the_geometry():
    """front: the tool point on the side n = h1 x h2 points to; up: the elbow above the line from
    axis 2 to axis 4 (towards +h1, these arms stand on the floor) while axis 4 is on the tool point's
    side of axis 2, the same bend where it passes over the shoulder (a label stays one continuous arm
    shape); every solution's labels checked from its own frames."""
    rng = np.random.default_rng(3)
    for convention in ("mdh", "dh"):
        for _ in range(6):
            robot = pitch_arm(rng, convention, reverse=False, base=False)
            g = robot.ik_geometry.lowdof
            q = rng.uniform(-PI, PI, (15, 4))
            T = kd.fk(robot, q)
            sol = kd.ik(robot, T[:, :3, 3], pitch=pitch_of(robot, T))
            F = fk_frames(robot, sol.q)                      # (15, 4, 6 or 5, 4, 4)
            k = 1 if convention == "mdh" else 0
            h1 = F[..., k, :3, 2]
            h2, S2 = F[..., k + 1, :3, 2], F[..., k + 1, :3, 3]
            E, W = F[..., k + 2, :3, 3], F[..., k + 3, :3, 3]
            n = np.cross(h1, h2)
            side = np.einsum("...i,...i->...", T[:, None, :3, 3] - F[..., k, :3, 3], n) * g.front
            up_dir = np.einsum("...i,...i->...", np.cross(W - S2, E - S2), h2)   # E left of S2 -> W about h2
            ahead = np.einsum("...i,...i->...", W - S2, n)     # axis 4 beside axis 2, along n
            out = side * g.front                                  # the tool point beside axis 1, along n
            front = np.array([1, 1, -1, -1]) > 0
            up = np.array([1, -1, 1, -1]) > 0
            ok = sol.valid & (np.abs(side) > 1e-6) & (np.abs(up_dir) > 1e-9)
            assert np.all((side > 0) == front, where=ok)
            # in the plane with basis (n, h1) (normal h2): the elbow bent up iff cross(W - S2, E - S2) . h2
            # has the sign of the side of axis 1 the tool point is on; where axis 4 is on that side of axis 2
            # too, that is E above the line S2 -> W
            assert np.all((up_dir * out > 0) == up, where=ok)
            assert np.all((up_dir * ahead > 0) == up, where=ok & (ahead * out > 0))
            assert (ok & (ahead * out > 0)).sum() > 0.5 * ok.sum()


def test_pose_random_arms_4_and_5():
    """Full poses from FK on random 4- and 5-axis arms (any tool frame): the original q is among the
    solutions, and every solution reaches the pose to 1e-9."""
    rng = np.random.default_rng(11)
    for dof in (4, 5):
        for convention in ("mdh", "dh"):
            for tool in ("any", "approach", None):
                for _ in range(4):
                    robot = pitch_arm(rng, convention, dof=dof, tool=tool)
                    assert robot.ik_geometry.lowdof is not None, robot.ik_geometry.why_not_lowdof
                    q = rng.uniform(-PI, PI, (15, dof))
                    T = kd.fk(robot, q)
                    sol = kd.ik(robot, T)
                    assert sol.q.shape == (15, 4, dof)
                    for i in range(15):
                        assert sol.valid[i].any(), sol.reason[i]
                        assert contains(_one(sol, i), q[i]), (dof, q[i], sol.q[i], sol.valid[i])
                        Ti = kd.fk(robot, sol.q[i][sol.valid[i]])
                        assert np.max(np.abs(Ti - T[i])) < 1e-9
                    assert np.all(sol.reason == "")


def _held(robot, T):
    """The point a refused pose holds: the tool point (4 joints) or the point of axis 5 nearest it,
    in the tool frame (3,)."""
    g = robot.ik_geometry.lowdof
    if robot.dof < 5:
        return np.zeros(3)
    return g.R0.T @ (g.o5 - g.p0)


def _closest_by_minimize(robot, T, starts):
    """The least orientation error (rad) with the held point on the target's, by SLSQP from several
    starts: an independent route to the closest pose."""
    c = _held(robot, T)
    target = T[:3, :3] @ c + T[:3, 3]

    def angle(q):
        return float(rotation_angle(T[:3, :3].T @ kd.fk(robot, q)[:3, :3]))

    def gap(q):
        if not np.all(np.isfinite(q)):
            return np.full(3, 1e3)
        F = kd.fk(robot, q)
        return F[:3, :3] @ c + F[:3, 3] - target

    def frob(q):   # |R(q) - R_target|^2 = 4 (1 - cos angle): smooth, and monotone in the angle
        if not np.all(np.isfinite(q)):
            return 1e3
        return float(np.sum((kd.fk(robot, q)[:3, :3] - T[:3, :3]) ** 2))

    best = math.inf
    for q0 in starts:
        r = minimize(frob, q0, method="SLSQP", constraints={"type": "eq", "fun": gap},
                     options=dict(ftol=1e-15, maxiter=500))
        if np.all(np.isfinite(r.x)) and np.max(np.abs(gap(r.x))) < 1e-8:
            best = min(best, angle(r.x))
    return best


@pytest.mark.parametrize("dof", [4, 5])
def test_inconsistent_pose_refused_with_the_closest(dof):
    """A pose turned off what the arm can hold is refused (not valid, not reachable, reason says how
    far the closest pose is), and that distance is the minimum of the orientation error with the
    held point on the target, found independently by scipy."""
    rng = np.random.default_rng(5 + dof)
    for convention in ("mdh", "dh"):
        for tool in ("approach", "any"):
            robot = pitch_arm(rng, convention, dof=dof, tool=tool)
            for _ in range(3):
                q = rng.uniform(-1.2, 1.2, dof)
                T = kd.fk(robot, q)
                turn = rpy_to_matrix(rng.uniform(-0.3, 0.3, 3))
                Tb = T.copy()
                Tb[:3, :3] = turn @ T[:3, :3]
                Tb[:3, 3] = T[:3, 3] + (T[:3, :3] - Tb[:3, :3]) @ _held(robot, T)   # the held point stays
                sol = kd.ik(robot, Tb)
                assert not sol.reachable and not sol.valid.any()
                assert sol.reason.startswith("not reachable with this orientation: the closest pose is ")
                d = sol._diag
                k = int(np.argmin(np.where(d.position_ok[0], d.angle[0], np.inf)))
                # the closest slot's own FK: its orientation error is the reported one, its held point on target
                F = kd.fk(robot, sol.q[k])
                c = _held(robot, T)
                assert np.linalg.norm(F[:3, :3] @ c + F[:3, 3] - (Tb[:3, :3] @ c + Tb[:3, 3])) < 1e-9
                assert abs(sol.orientation_error[k] - d.angle[0, k]) < 1e-9
                assert f"{math.degrees(d.angle[0, k]):.4g} deg" in sol.reason
                ref = _closest_by_minimize(robot, Tb, [q, sol.q[k], *rng.uniform(-PI, PI, (4, dof))])
                assert abs(ref - d.angle[0, k]) < 2e-6, (ref, d.angle[0, k])
                assert np.all(np.isfinite(sol.q))


def desk_arm():
    """The 4-axis desktop arm of the user's question: waist, shoulder, elbow, wrist pitch;
    0.25 / 0.30 / 0.25 / 0.10 m (base height, upper arm, forearm, hand to the gripper point)."""
    links = [Link(alpha=0.0, a=0.0, d=0.25), Link(alpha=PI / 2, a=0.0, d=0.0), Link(alpha=0.0, a=0.30, d=0.0),
             Link(alpha=0.0, a=0.25, d=0.0)]
    return Robot(links, convention="mdh", tool=Frame.from_xyz_rpy((0.10, 0.0, 0.0)), name="desk arm")


def test_desk_arm_gripper_down():
    """pitch = -90 deg: four labelled closed-form solutions, each with the gripper pointing straight
    down (its approach direction, the tool's x axis, is -z) at the point; front-up by hand: q1 =
    atan2(y, x), and the wrist 0.10 m above the point."""
    robot = desk_arm()
    p = np.array([0.35, 0.10, 0.05])
    sol = kd.ik(robot, p, pitch=-PI / 2)
    assert sol.method == "analytic" and sol.branches == LABELS and sol.valid.all() and sol.reason == ""
    T = kd.fk(robot, sol.q)
    np.testing.assert_allclose(T[:, :3, 3], np.broadcast_to(p, (4, 3)), atol=1e-12)
    np.testing.assert_allclose(T[:, :3, 0], np.broadcast_to([0.0, 0.0, -1.0], (4, 3)), atol=1e-12)
    q = sol.branch("front-up")[0]
    assert abs(q[0] - math.atan2(0.10, 0.35)) < 1e-12
    # wrist at (r, 0.15) in the arm's plane from the base; shoulder at height 0.25: a planar 2-link by hand
    r, z = math.hypot(0.35, 0.10), 0.05 + 0.10 - 0.25
    c3 = (r * r + z * z - 0.30 ** 2 - 0.25 ** 2) / (2 * 0.30 * 0.25)
    q3 = -math.acos(c3)   # elbow up: bent the negative way about axis 2 (which points along -y at q1 = 0)
    q2 = math.atan2(z, r) - math.atan2(0.25 * math.sin(q3), 0.30 + 0.25 * math.cos(q3))
    np.testing.assert_allclose(q, [math.atan2(0.10, 0.35), q2, q3, -PI / 2 - q2 - q3], atol=1e-12)


def test_desk_arm_position_alone_is_solved_with_the_gripper_down():
    """A point alone: the four labelled closed-form solutions at the default pitch, -90 deg (the same as
    asking for it), each reaching the point with the gripper pointing straight down (FK), and the note
    says so; with q0 the redundant family's solution nearest it, numerically, as before."""
    robot = desk_arm()
    p = np.array([0.35, 0.10, 0.05])
    sol = kd.ik(robot, p)
    assert sol.method == "analytic" and sol.branches == LABELS and sol.valid.all() and sol.reason == ""
    np.testing.assert_array_equal(sol.q, kd.ik(robot, p, pitch=-PI / 2).q)
    T = kd.fk(robot, sol.q)
    np.testing.assert_allclose(T[:, :3, 3], np.broadcast_to(p, (4, 3)), atol=1e-12)
    np.testing.assert_allclose(T[:, :3, 0], np.broadcast_to([0.0, 0.0, -1.0], (4, 3)), atol=1e-12)
    assert sol.note == ("a position alone: solved at the default tool pitch, -90 deg (pointing straight down); the "
                        "arm's solutions for a point form a family over the pitch, these are the closed form's at it")
    assert kd.ik(robot, p, method="analytic").method == "analytic"
    near = kd.ik(robot, p, q0=np.zeros(4))
    assert near.method == "numeric" and near.branches == ("nearest",)
    assert "redundant" in near.note and near.search.redundant
    np.testing.assert_allclose(kd.fk(robot, near.q[0])[:3, 3], p, atol=1e-9)


def test_desk_arm_position_alone_out_of_the_gripper_down_reach_takes_the_nearest_pitch():
    """Stretched out at shoulder height the gripper cannot point down: every branch takes the pitch
    nearest -90 deg that it can (the arm's edge of reach), valid; FK reaches the point at that pitch,
    which the note states, and no pitch nearer -90 deg reaches the point."""
    robot = desk_arm()
    p = np.array([0.6, 0.0, 0.25])
    sol = kd.ik(robot, p)
    assert sol.method == "analytic" and sol.valid.all() and bool(sol.boundary)
    T = kd.fk(robot, sol.q)
    np.testing.assert_allclose(T[:, :3, 3], np.broadcast_to(p, (4, 3)), atol=1e-12)
    got = pitch_of(robot, T)
    np.testing.assert_allclose(got, got[0], atol=1e-9)
    assert -PI / 2 < got[0] < 0.0 and f"can take here, {math.degrees(got[0]):.4g} deg;" in sol.note
    # by hand: the wrist 0.10 m back along the approach direction is at the stretched reach 0.55 m from the
    # shoulder (height 0.25): (0.6 - 0.1 cos t)^2 + (0.1 sin t)^2 = 0.55^2, t = -pitch
    c = (0.6 ** 2 + 0.1 ** 2 - 0.55 ** 2) / (2 * 0.6 * 0.1)
    assert abs(got[0] + math.acos(c)) < 1e-9
    scan = np.linspace(-PI / 2, got[0], 200)[:-1]
    assert not kd.ik(robot, np.broadcast_to(p, (199, 3)), pitch=scan).valid.any()


@pytest.mark.parametrize("dof", [4, 5])
def test_position_alone_on_random_pitch_arms(dof):
    """Random 4- and 5-axis pitch arms, random reachable points: every valid solution of the point alone
    reaches it (FK, 1e-9 m); a branch that reaches the point at -90 deg takes -90 deg (the same solution
    as asking for it), any other takes the pitch nearest -90 deg at which that branch reaches the point
    (the pitches between, the short way round, are refused on that branch, by a scan)."""
    rng = np.random.default_rng(40 + dof)
    checked = off = 0
    for convention in ("mdh", "dh"):
        for _ in range(5):
            robot = pitch_arm(rng, convention, dof=dof, tool="approach")
            q = rng.uniform(-PI, PI, (12, dof))
            if dof == 5:
                q[:, 4] = 0.0   # the roll a point alone gets: 0 (q0's without q0)
            p = kd.fk(robot, q)[:, :3, 3]
            sol = kd.ik(robot, p)
            down = kd.ik(robot, p, pitch=np.full(12, -PI / 2))
            assert sol.method == "analytic" and sol.branches == LABELS
            for i in range(12):
                assert sol.valid[i].any(), sol.reason[i]
                for k in np.flatnonzero(sol.valid[i]):
                    T = kd.fk(robot, sol.q[i, k])
                    assert np.linalg.norm(T[:3, 3] - p[i]) < 1e-9
                    got = float(pitch_of(robot, T))
                    if down.valid[i, k]:
                        assert wrapped(got + PI / 2) < 1e-9
                        assert np.all(wrapped(sol.q[i, k] - down.q[i, k]) < 1e-9)
                    else:
                        off += 1
                        nearer = -PI / 2 + np.linspace(0.0, math.remainder(got + PI / 2, 2 * PI), 60)[:-1]
                        scan = kd.ik(robot, np.broadcast_to(p[i], (59, 3)), pitch=nearer, branch=LABELS[k])
                        assert not scan.valid.any()
                    checked += 1
    assert checked > 2 * 5 * 12 * 2 and off > 0


def test_pitch_bad_inputs():
    robot = desk_arm()
    T = kd.fk(robot, np.zeros(4))
    with pytest.raises(kd.InputError, match="pitch goes with a position target"):
        kd.ik(robot, T, pitch=0.3)
    with pytest.raises(kd.InputError, match="pitch must be finite"):
        kd.ik(robot, [0.3, 0, 0.2], pitch=float("nan"))
    with pytest.raises(kd.InputError, match="pitch must broadcast"):
        kd.ik(robot, [0.3, 0, 0.2], pitch=[0.1, 0.2])
    with pytest.raises(kd.InputError, match="3-joint arm places its tool point only"):
        kd.ik(_three_joint(), [0.3, 0, 0.2], pitch=0.3)


def _three_joint():
    links = [Link(alpha=0.0, a=0.0, d=0.2), Link(alpha=PI / 2, a=0.0, d=0.0), Link(alpha=0.0, a=0.3, d=0.0)]
    return Robot(links, convention="mdh", tool=Frame.from_xyz_rpy((0.25, 0.0, 0.0)), name="3R")


def test_pitch_not_held_is_refused_with_the_nearest_pitch():
    """A point the hand reaches only at other pitches: not valid, and the reason names the nearest
    pitch, which the slot holds (FK)."""
    robot = desk_arm()
    p = np.array([0.62, 0.0, 0.25])      # nearly stretched out at shoulder height: only about horizontal
    sol = kd.ik(robot, p, pitch=-PI / 2)
    assert not sol.reachable and not sol.valid.any()
    assert sol.reason.startswith("not reachable with this pitch: the nearest pitch the hand can take at this "
                                 "point is ")
    d = sol._diag
    k = int(np.argmin(d.angle[0]))
    T = kd.fk(robot, sol.q[k])
    np.testing.assert_allclose(T[:3, 3], p, atol=1e-12)
    got = pitch_of(robot, T)
    assert abs(got - d.pitch_reached[0, k]) < 1e-12 and f"{math.degrees(got):.4g} deg" in sol.reason
    # no pitch nearer -90 deg reaches: a scan of the pitch shows where the arm stops reaching
    scan = np.linspace(-PI / 2, got, 200)[:-1]
    assert not kd.ik(robot, np.broadcast_to(p, (199, 3)), pitch=scan).valid.any()
    assert kd.ik(robot, p, pitch=got + 1e-9 * np.sign(got + PI / 2)).valid.any()


def test_cli_desk_arm_pitch_down(capsys, tmp_path):
    """`kinedyn ik X Y Z --pitch -90` on the desk arm: four labelled closed-form solutions, each with
    the gripper pointing straight down (FK of the printed angles); a point alone: the same, at the
    default pitch; with --near the redundant family's answer nearest it."""
    from kinedyn.cli import main

    path = tmp_path / "desk.toml"
    kd.save_robot(desk_arm(), path)
    assert main(["ik", "0.35", "0.1", "0.05", "--pitch", "-90", "--deg", "--robot", str(path)]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert lines[0] == ("desk arm: tool point at (0.35, 0.1, 0.05) m, pitch -90 deg: 4 valid solutions "
                        "(closed form, waist and three pitch axes)")
    rows = [ln.split() for ln in lines[2:]]
    assert [r[0] for r in rows] == list(LABELS)
    q = np.radians([[float(x) for x in r[1:5]] for r in rows])  # printed in degrees, as --deg asks
    assert all(r[5] == "yes" and r[-1] == "-90.000000" for r in rows)
    T = kd.fk(desk_arm(), q)
    np.testing.assert_allclose(T[:, :3, 3], np.broadcast_to([0.35, 0.1, 0.05], (4, 3)), atol=2e-6)
    np.testing.assert_allclose(T[:, :3, 0], np.broadcast_to([0.0, 0.0, -1.0], (4, 3)), atol=2e-6)
    # the same in radians (the file's unit): the same solutions, the pitch column in rad
    assert main(["ik", "0.35", "0.1", "0.05", "--pitch", repr(-np.pi / 2), "--robot", str(path)]) == 0
    rows_rad = [ln.split() for ln in capsys.readouterr().out.splitlines()[2:]]
    np.testing.assert_allclose([[float(x) for x in r[1:5]] for r in rows_rad], q, atol=2e-6)
    assert all(r[-1] == "-1.570796" for r in rows_rad)
    # a point alone: the same four solutions at the default pitch, with the pitch column and the note
    assert main(["ik", "0.35", "0.1", "0.05", "--deg", "--robot", str(path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == ("desk arm: tool point at (0.35, 0.1, 0.05) m: 4 valid solutions (closed form, waist and "
                        "three pitch axes)")
    assert lines[1].startswith("  a position alone: solved at the default tool pitch, -90 deg (pointing straight "
                               "down)")
    assert lines[2] == "  (another pitch: --pitch ANGLE (deg); the solution nearest a configuration: --near Q ...)"
    rows_alone = [ln.split() for ln in lines[4:]]
    assert [r[0] for r in rows_alone] == list(LABELS) and all(r[-1] == "-90.000000" for r in rows_alone)
    np.testing.assert_allclose(np.radians([[float(x) for x in r[1:5]] for r in rows_alone]), q, atol=2e-6)
    # with --near: the redundant family's solution nearest it (numeric)
    assert main(["ik", "0.35", "0.1", "0.05", "--near", "0", "0", "0", "0", "--robot", str(path)]) == 0
    out = capsys.readouterr().out
    assert "(numeric)" in out.splitlines()[0] and "redundant arm" in out and "nearest" in out


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_pitch_on_5_axis_arms_leaves_the_roll_free(convention):
    """A 5-axis arm given a point and a pitch: q5 (the roll about the approach direction) is free and
    takes q0's; with q0 = the original q, that q is among the solutions, every solution reaches the
    point at the pitch, and the note says the roll is free."""
    rng = np.random.default_rng(21 + len(convention))
    for _ in range(6):
        robot = pitch_arm(rng, convention, dof=5, tool="approach")
        assert robot.ik_geometry.lowdof.approach is not None
        q = rng.uniform(-PI, PI, (20, 5))
        T = kd.fk(robot, q)
        sol = kd.ik(robot, T[:, :3, 3], pitch=pitch_of(robot, T), q0=q)
        for i in range(20):
            assert contains(_one(sol, i), q[i])
            Ti = kd.fk(robot, sol.q[i][sol.valid[i]])
            assert np.max(np.linalg.norm(Ti[:, :3, 3] - T[i, :3, 3], axis=-1)) < 1e-9
            assert np.max(wrapped(pitch_of(robot, Ti) - pitch_of(robot, T[i]))) < 1e-9
            np.testing.assert_allclose(sol.q[i][:, 4], wrapped(q[i, 4]) * np.sign(q[i, 4]), atol=1e-12)
        assert "the wrist roll (q5)" in sol.note[0]


def test_pitch_on_a_5_axis_arm_with_its_tool_turned_off_the_roll_axis_is_refused():
    rng = np.random.default_rng(2)
    robot = pitch_arm(rng, "mdh", dof=5, tool="approach")
    bent = robot.replace(tool=Frame.from_xyz_rpy((0.0, 0.0, 0.05), (PI / 2, 0.0, 0.0)))   # z across axis 5
    assert bent.ik_geometry.lowdof is not None and bent.ik_geometry.lowdof.approach is None
    with pytest.raises(kd.InputError, match="pitch is not defined for this arm"):
        kd.ik(bent, [0.3, 0.0, 0.2], pitch=0.0)


@pytest.mark.parametrize("name", ["ur5e", "kr6_r900"])
def test_pitch_on_6_axis_arms_by_the_weighted_numeric_solver(name):
    """An arm of 6 joints without the pitch closed form: the numeric solver with the turn about the
    approach direction (tool z) free gives the redundant family's answer nearest q0; it reaches the
    point (1e-9 m) at the pitch (1e-9 rad), by this file's own pitch of the tool's z axis."""
    robot = kd.load_robot(name)
    h1, o1 = axes(robot)
    rng = np.random.default_rng(4)
    q = rng.uniform(-1.0, 1.0, (6, 6))
    T = kd.fk(robot, q)
    a = T[:, :3, 2]
    up = a @ h1
    v = T[:, :3, 3] - o1
    flat = a - up[:, None] * h1
    out = np.sign(np.einsum("ij,ij->i", flat, v - (v @ h1)[:, None] * h1))
    pitch = np.arctan2(up, out * np.linalg.norm(flat, axis=-1))
    sol = kd.ik(robot, T[:, :3, 3], pitch=pitch, q0=q + 0.05)
    assert sol.method == "numeric" and sol.branches == ("nearest",) and sol.reaches.all()
    assert all("redundant arm" in s for s in sol.note)
    F = kd.fk(robot, sol.q[:, 0])
    assert np.max(np.linalg.norm(F[:, :3, 3] - T[:, :3, 3], axis=-1)) < 1e-9
    assert np.max(wrapped(kd.kinematics.inverse_lowdof.tool_pitch(robot, sol.q[:, 0]) - pitch)) < 1e-9
    fz = F[:, :3, 2]
    got = np.arctan2(fz @ h1, np.sign(np.einsum("ij,ij->i", fz - (fz @ h1)[:, None] * h1, v - (v @ h1)[:, None] * h1))
                     * np.linalg.norm(fz - (fz @ h1)[:, None] * h1, axis=-1))
    assert np.max(wrapped(got - pitch)) < 1e-9
    with pytest.raises(kd.InputError, match="pitch and weights"):
        kd.ik(robot, T[0, :3, 3], pitch=0.1, weights=(1, 1, 0.5, 0, 0, 0))


def test_pose_on_a_3_joint_arm_is_held_or_refused_with_the_closest():
    """The report's arm (and a random waist-shoulder-elbow arm) given a whole pose: its four position
    solutions fix the orientation, so a pose from FK is held by its own q, and a turned one is refused
    with the closest (the tool point held), checked by scipy."""
    rng = np.random.default_rng(9)
    for robot in (kd.rrr(), _three_joint()):
        for _ in range(4):
            q = rng.uniform(-2.0, 2.0, 3)
            T = kd.fk(robot, q)
            sol = kd.ik(robot, T)
            assert sol.method == "analytic" and sol.branches == LABELS
            assert contains(sol, q) and sol.reason == ""
            F = kd.fk(robot, sol.q[sol.reaches])
            assert np.max(np.abs(F - T)) < 1e-9
            Tb = T.copy()
            Tb[:3, :3] = rpy_to_matrix(rng.uniform(-0.4, 0.4, 3)) @ T[:3, :3]
            bad = kd.ik(robot, Tb)
            assert not bad.reachable and not bad.reaches.any()
            assert bad.reason.startswith("not reachable with this orientation: the closest pose is ")
            best = float(np.min(bad.orientation_error))
            assert f"{math.degrees(best):.4g} deg / 0 mm" in bad.reason
            ref = _closest_by_minimize(robot, Tb, [q, *bad.q, *rng.uniform(-PI, PI, (3, 3))])
            assert abs(ref - best) < 2e-6, (ref, best)
    far = np.eye(4)
    far[:3, 3] = (10.0, 0.0, 0.0)
    sol = kd.ik(kd.rrr(), far)
    assert not sol.reachable and sol.reason.startswith("out of reach by 4.05 m")


def test_a_study_ik_point_on_the_desk_arm_is_tabled_at_the_default_pitch():
    """A study's `[ik] points` (positions) on the 4-axis arm: the report's table holds the four labelled
    closed-form solutions with the gripper down, each checked by FK, and its caption says the pitch."""
    from pathlib import Path

    from kinedyn.kinematics.inverse_lowdof import tool_pitch
    from kinedyn.report.kinematics import ik_table
    from kinedyn.report.sections.ik import solved_how

    robot = kd.load_robot(Path(__file__).parent / "data" / "engineer_arm.toml")
    p = np.array([0.257, 0.321, 0.321])
    table = ik_table(robot, p)
    assert [r.branch for r in table.solutions] == list(LABELS) and all(r.valid for r in table.solutions)
    q = np.array([r.q for r in table.solutions])
    np.testing.assert_allclose(kd.fk(robot, q)[:, :3, 3], np.broadcast_to(p, (4, 3)), atol=1e-12)
    np.testing.assert_allclose(tool_pitch(robot, q), -PI / 2, atol=1e-12)
    assert all(r.residual < 1e-12 for r in table.solutions)
    assert solved_how(table).startswith("solved in closed form (a position alone: solved at the default tool pitch, "
                                        "-90 deg (pointing straight down)")
    up = q[0]   # front-up: the elbow above the line from shoulder to wrist (the arm's plane, by hand)
    F = fk_frames(robot, up)
    S, E, W = F[2, :3, 3], F[3, :3, 3], F[4, :3, 3]
    t = (E - S) @ (W - S) / ((W - S) @ (W - S))
    assert E[2] > S[2] + t * (W[2] - S[2])
