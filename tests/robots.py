"""Random robots for property tests: random DH tables (both conventions, revolute and prismatic),
random masses, centres of mass and physically valid inertia tensors. Seeded by the caller."""

from __future__ import annotations

import numpy as np

from kinedyn import Frame, Inertial, Link, Robot


def random_inertia(rng, mass: float) -> np.ndarray:
    """A physically valid inertia tensor (3, 3) about the com: a random box, randomly rotated."""
    dims = rng.uniform(0.05, 0.6, 3)
    Ix = mass * (dims[1] ** 2 + dims[2] ** 2) / 12
    Iy = mass * (dims[0] ** 2 + dims[2] ** 2) / 12
    Iz = mass * (dims[0] ** 2 + dims[1] ** 2) / 12
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    I = Q @ np.diag([Ix, Iy, Iz]) @ Q.T
    return 0.5 * (I + I.T)


def random_robot(rng, n: int = 3, convention: str = "mdh", prismatic: bool | None = None,
                 inertia: bool = True, tool: bool = True, base: bool = False) -> Robot:
    """A random serial arm with n joints.

    ``prismatic=None`` makes each joint prismatic with probability 0.25; True/False forces at least
    one / none.
    """
    kinds = rng.uniform(size=n) < 0.25 if prismatic is None else np.zeros(n, bool)
    if prismatic:
        kinds[rng.integers(n)] = True
    links = []
    for i in range(n):
        inertial = None
        if inertia:
            m = rng.uniform(0.2, 5.0)
            inertial = Inertial(m, rng.uniform(-0.3, 0.3, 3), random_inertia(rng, m))
        links.append(Link(alpha=rng.uniform(-np.pi, np.pi), a=rng.uniform(-0.6, 0.6),
                          d=rng.uniform(-0.6, 0.6), theta=rng.uniform(-np.pi, np.pi) if kinds[i] else 0.0,
                          offset=rng.uniform(-1, 1), joint="prismatic" if kinds[i] else "revolute",
                          inertial=inertial))
    tool_frame = (Frame.from_xyz_rpy(rng.uniform(-0.3, 0.3, 3), rng.uniform(-np.pi, np.pi, 3))
                  if tool else None)
    base_frame = (Frame.from_xyz_rpy(rng.uniform(-0.5, 0.5, 3), rng.uniform(-np.pi, np.pi, 3))
                  if base else None)
    return Robot(links, convention=convention, tool=tool_frame, base=base_frame,
                 gravity=(0.0, 0.0, -9.81), name=f"random {convention} {n}")


def pin_q(model, q):
    """Our joint vector -> a Pinocchio model's configuration (a continuous joint is (cos, sin))."""
    out = []
    for j in model.joints[1:]:
        x = q[j.idx_v]
        out += [np.cos(x), np.sin(x)] if j.nq == 2 else [x]
    return np.array(out)
