"""Size the drives of a whole study: the one function the command line and the report both call."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import InputError
from .cycle import DutyCycle, duty_cycle
from .ratios import feasible_ratios
from .requirements import Requirements, requirements
from .search import FastestResult, PayloadResult, fastest_scaling, max_payload
from .select import Selection, select_drives

__all__ = ["StudySizing", "size_study", "study_motions"]


def study_motions(study):
    """The study's motions as planned by :func:`kinedyn.planning.plan_study`, sampled every
    ``study.dt``: a list of (name, (t, q, qd, qdd)). Sizing consumes plans; it does not plan.
    A motion that cannot be carried out raises the planner's StudyError (exit 1)."""
    from ..planning import plan_study

    return [(p.name, p.sample(study.dt)) for p in plan_study(study)]


@dataclass(frozen=True)
class StudySizing:
    """Everything ``kinedyn size`` shows.

    ``selection`` is None without a catalogue; then ``example_intervals`` holds, per joint, the exact
    feasible ratio set of each motor of the example catalogue ((motor, RatioSet) pairs; the set is None
    on a slider without a transmission). A slider's ratio is its gearbox's, between the motor and the
    screw (pinion) of ``cycle.transmissions``; ``screws`` the sliders' screw catalogues, {joint (0-based):
    mounted screws}, from which the selection chooses.
    """

    spec: object
    cycle: DutyCycle
    requirements: Requirements
    motions: tuple
    motors: tuple | None
    catalog_label: str | None
    gearboxes: tuple | None
    selection: Selection | None
    example_motors: tuple | None = None
    example_intervals: tuple | None = None
    fastest: FastestResult | None = None
    payload: PayloadResult | None = None
    screws: dict | None = None

    def drive_load(self, i: int):
        """The history joint ``i``'s (0-based) chosen drive runs on: a slider's on the shaft of the screw chosen
        from its catalogue, else :meth:`DutyCycle.joint` (N m, rad/s)."""
        js = None if self.selection is None else next((j for j in self.selection.joints if j.joint == i), None)
        if js is not None and js.transmission is not None:
            return js.transmission.shaft(self.cycle.joint_side(i))
        return self.cycle.joint(i)

    def screw_checks(self) -> dict:
        """{joint (0-based): tuple of :class:`kinedyn.sizing.ScrewCheck`}: each slider's screw (the study's one
        screw, or every screw of its catalogue) against its cycle."""
        from .transmission import check_screw

        out = {}
        for i in range(self.cycle.n):
            tr = self.cycle.transmission(i)
            cands = (self.screws or {}).get(i) or ((tr,) if tr is not None and tr.kind == "screw" else ())
            if cands:
                out[i] = tuple(check_screw(self.cycle.joint_side(i), t) for t in cands)
        return out

    @property
    def feasible(self) -> bool:
        return self.selection is None or self.selection.feasible


def size_study(study, spec=None, motors=None, gearboxes=None, catalog_label=None, workspace=True) -> StudySizing:
    """Requirements, and with ``motors`` the selection (plus fastest and payload when ``spec`` asks).

    Parameters
    ----------
    study : kinedyn.io.study.Study
    spec : kinedyn.io.catalog.SizingSpec, optional
        Default: ``study.sizing``, else the defaults.
    motors, gearboxes : sequence of Motor / Gearbox, optional
        Already read catalogues (default: the files ``spec`` names, if any).
    """
    from ..io.catalog import EXAMPLE_MOTORS, SizingSpec, example_path, read_gearboxes, read_motors

    spec = spec if spec is not None else (study.sizing or SizingSpec())
    if motors is None and spec.catalog is not None:
        motors, catalog_label = read_motors(spec.catalog), str(spec.catalog)
    if gearboxes is None and spec.gearboxes is not None:
        gearboxes = read_gearboxes(spec.gearboxes)
    if not study.motions:
        raise InputError(f"{study.source}: the study has no [[motion]]: nothing to size")
    robot = study.robot
    if not robot.has_inertia:
        raise InputError(f"{study.source}: the robot has links without mass properties: sizing needs them")
    transmissions = spec.transmission_list(robot.dof, str(study.source))
    screws = spec.screw_catalogs(robot.dof, str(study.source))
    for j, t in [*enumerate(transmissions or ()), *((j, True) for j in screws)]:
        if t is not None and robot.revolute[j]:
            raise InputError(f"{study.source}: transmission: joint {j + 1} is revolute: a screw or pinion drives a "
                             "prismatic joint")
    motions = study_motions(study)
    names = [n for n, _ in motions]
    hist = [h for _, h in motions]
    cycle = duty_cycle(robot, hist, spec.dwell, names, transmissions)
    req = requirements(cycle, robot, workspace=workspace)
    common = dict(ratios=spec.ratios, gearboxes=gearboxes, efficiency=spec.efficiency,
                  gear_inertia=spec.gear_inertia, safety=spec.safety)
    if motors is None:
        ex = read_motors(example_path(EXAMPLE_MOTORS))

        def sized(i):  # a slider without a transmission has no ratio interval: its force is in N
            return cycle.revolute[i] or cycle.transmission(i) is not None

        intervals = tuple(tuple((m, feasible_ratios(cycle.joint(i), m, spec.efficiency, spec.gear_inertia,
                                                    spec.safety, low=1.0) if sized(i) else None)
                                for m in ex) for i in range(cycle.n))
        return StudySizing(spec, cycle, req, tuple(names), None, None, None, None, ex, intervals, screws=screws)
    sel = select_drives(cycle, motors, objective=spec.objective, max_ratio=spec.max_ratio, screws=screws, **common)
    fast = pay = None
    drives = [j.best for j in sel.joints]
    transmissions = sel.transmissions(cycle)  # a screw catalogue's chosen screws
    if spec.fastest and sel.feasible:
        fast = fastest_scaling(robot, hist, drives, spec.dwell, names, spec.safety, transmissions=transmissions)
    if spec.payload is not None and sel.feasible:
        a, b, step = spec.payload
        grid = np.arange(a, b + step * 1e-9, step)
        pay = max_payload(robot, hist, drives, grid, spec.dwell, names, spec.safety, transmissions=transmissions)
    return StudySizing(spec, cycle, req, tuple(names), tuple(motors), catalog_label, gearboxes, sel,
                       fastest=fast, payload=pay, screws=screws)


def with_options(spec, **changes):
    """``spec`` with the given fields changed (None values are ignored)."""
    return replace(spec, **{k: v for k, v in changes.items() if v is not None})

