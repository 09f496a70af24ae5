"""Inverse kinematics (placeholder: being written)."""


class IKSolutions:
    pass


def ik(robot, position, **kw):
    raise NotImplementedError
