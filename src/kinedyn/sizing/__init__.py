"""Drive sizing from torque histories: duty cycle, requirements, gear-ratio intervals, catalogue selection.

Sizing consumes sampled motions; it does not plan them. The layers, bottom up:

- :mod:`.cycle`: :func:`duty_cycle` (motions in order with holds) -> :class:`DutyCycle`;
- :mod:`.requirements`: :func:`requirements`, what each joint needs (peak, RMS with holding, speed,
  power, energy, worst static gravity);
- :mod:`.transmission`: :class:`Transmission`, a slider's screw or pinion (its history on the shaft);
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
from .transmission import Transmission

__all__ = ["DriveCheck", "DutyCycle", "FastestResult", "PayloadResult", "drives_feasible", "fastest_scaling",
           "max_payload", "Gearbox", "JointLoad", "JointSelection", "Motor", "OBJECTIVES", "RatioSet",
           "Requirements", "Selection", "Transmission", "check_drive", "cycle_from_histories", "duty_cycle", "explain",
           "feasible_ratios", "motor_torque", "requirements", "select_drives", "without_rotors",
           "workspace_gravity"]
