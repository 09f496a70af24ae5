"""Drive sizing from torque histories: duty cycle, requirements, gear-ratio intervals, catalogue selection.

Sizing consumes sampled motions; it does not plan them. The layers, bottom up:

- :mod:`.cycle`: :func:`duty_cycle` (motions in order with holds) -> :class:`DutyCycle`;
- :mod:`.requirements`: :func:`requirements`, what each joint needs (peak, RMS with holding, speed,
  power, energy, worst static gravity);
- :mod:`.transmission`: :class:`Transmission`, a slider's screw or pinion (its history on the shaft, by
  the power's direction, self-locking screws included), :func:`check_screw` (critical speed, buckling,
  load rating and life) and :class:`Screw` (a screw catalogue's row);
- :mod:`.drive`: :class:`Motor`, :class:`Gearbox`, :func:`check_drive` (one motor + ratio on one joint);
- :mod:`.ratios`: :func:`feasible_ratios`, the exact interval(s) of feasible ratios per motor;
- :mod:`.select`: :func:`select_drives`, the best drive per joint of a catalogue;
- :mod:`.search`: :func:`fastest_scaling` and :func:`max_payload` for chosen drives.

Catalogue files are read by :func:`kinedyn.io.catalog.read_motors` / ``read_gearboxes``.
"""

from .cycle import DutyCycle, JointLoad, cycle_from_histories, duty_cycle, without_rotors
from .drive import DriveCheck, Gearbox, Motor, check_drive, motor_torque
from .ratios import RatioSet, feasible_ratios
from .requirements import Requirements, requirements, workspace_gravity
from .search import FastestResult, PayloadResult, drives_feasible, fastest_scaling, max_payload
from .select import OBJECTIVES, JointSelection, Selection, explain, select_drives
from .transmission import FIXITIES, Screw, ScrewCheck, Transmission, check_screw

__all__ = ["check_drive", "check_screw", "cycle_from_histories", "DriveCheck", "drives_feasible", "duty_cycle",
           "DutyCycle", "explain", "fastest_scaling", "FastestResult", "feasible_ratios", "FIXITIES", "Gearbox",
           "JointLoad", "JointSelection", "max_payload", "Motor", "motor_torque", "OBJECTIVES", "PayloadResult",
           "RatioSet", "Requirements", "requirements", "Screw", "ScrewCheck", "select_drives", "Selection",
           "Transmission", "without_rotors", "workspace_gravity"]
