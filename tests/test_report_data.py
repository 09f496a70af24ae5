"""What compute_study hands the report's sections: frozen records, and results.json as their fields, key by key.

The key layout below is results.json as it was written when the numbers were dicts with string keys; the
records must keep it (users read the file by these keys).
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.io.study import study_from_toml
from kinedyn.io.study_template import study_template

MOTIONS = '''
[[motion]]
name = "a line"
kind = "line"
from = [1.3, 1.3, 1.3]
to = [2.0, 2.5, 2.5]
hand_speed = 2.0

[[motion]]
name = "via q"
kind = "via"
points_q = [[0.0, 0.0, 0.0], [0.5, -0.5, 1.0], [1.0, 0.2, 0.3]]
durations = [0.6, 0.8]
method = "quintic-blend"

[[motion]]
name = "via hand"
kind = "via"
points = [[1.3, 1.3, 1.3], [1.8, 2.0, 2.0], [2.0, 2.5, 2.5]]
durations = [0.6, 0.8]

[[motion]]
name = "circ"
kind = "circle"
center = [1.5, 1.5, 2.0]
radius = 0.5
normal = [0.0, 0.0, 1.0]
duration = 2.0
profile = "quintic"
'''

TOP = ["kinedyn_version", "title", "source", "units", "robot", "hand_at_q0", "assumptions", "ik", "circle", "motions",
       "requirements", "readout", "errata"]
SAMPLES = ["hand_speed", "hand_acc", "warnings", "t", "q", "qd", "qdd", "duration", "hand", "coefficients", "peak_qd",
           "peak_qd_t", "peak_qdd", "peak_qdd_t", "torque", "power", "peak_tau", "peak_tau_t", "rms_tau",
           "peak_power", "peak_power_t", "part_peaks", "parts_at_peak"]
MOTION_KEYS = {
    "report motion": ["name", "kind", "profile", "q0", "qf", "branch_start", "branch_end", "start", "end", *SAMPLES],
    "a line": ["name", "kind", "profile", "branch", "start", "end", *SAMPLES],
    "via q": ["name", "kind", "profile", "points_q", *SAMPLES],
    "via hand": ["name", "kind", "profile", "points_q", "branch", *SAMPLES],
    "circ": ["name", "kind", "profile", "branch", "center", "radius", "normal", *SAMPLES],
}
ASSUMPTION_KEYS = ["gravity", "inertia_model", "link_mass", "cylinder_radius", "tool_xyz", "tool_rpy", "payload_mass",
                   "payload_com", "payload_inertia", "revolute", "gear_ratio", "motor_inertia", "reflected_inertia",
                   "viscous", "coulomb", "coulomb_negative", "torque_parts"]
IK_KEYS = ["target", "reachable", "reason", "method", "note", "boundary", "waist_axis", "solutions", "redundant"]
ROW_KEYS = ["branch", "q", "valid", "reaches", "within_limits", "residual"]
ERRATA_KEYS = {"matlab_d_on_joint2": ["lengths", "matlab_hand", "hand"], "theta2": ["points", "why"],
               "coefficients": ["report", "ours"], "solution_count": None,
               "mass_matrix": ["q", "report_rows_23", "report_M23", "report_M32", "ours", "asymmetry", "min_eig"],
               "torque_lengths": ["peak_wrong", "peak_right"], "x_over_c1": ["target", "c1", "x_over_c1", "r", "ik"]}
POINT_KEYS = ["point", "target", "report_theta2", "theta2", "report_q", "q", "branch", "report_hand", "report_miss",
              "cramer"]
CRAMER_KEYS = ["theta1", "c3", "s3", "theta3", "det", "det_s2", "det_c2", "s2", "c2", "theta2"]


@pytest.fixture(scope="module")
def computed():
    from kinedyn.report.compute import compute_study
    from kinedyn.report.writer import results_dict

    text = study_template().replace("dt = 0.01 ", "dt = 0.05 ").replace("[sections]", MOTIONS + "\n[sections]")
    study = study_from_toml(text, "mixed.toml")
    data = compute_study(study)
    return data, json.loads(json.dumps(results_dict(study, data), allow_nan=False))


@pytest.fixture(scope="module")
def report_computed():
    """The report's own study (only it has the errata; sampled every 0.05 s, which keeps it the report's)."""
    from kinedyn.report.compute import compute_study
    from kinedyn.report.writer import results_dict

    study = study_from_toml(study_template().replace("dt = 0.01 ", "dt = 0.05 "), "report.toml")
    assert study.is_report_study
    data = compute_study(study)
    return data, json.loads(json.dumps(results_dict(study, data), allow_nan=False))


def test_results_json_keeps_its_keys_in_order(computed, report_computed):
    data, doc = computed
    report = report_computed[1]
    assert doc["errata"] is None and list(report) == TOP  # the report's arm with other motions: not its study
    assert list(doc) == TOP
    assert [m["name"] for m in doc["motions"]] == list(MOTION_KEYS)
    for m in doc["motions"]:
        assert list(m) == MOTION_KEYS[m["name"]], m["name"]
        assert list(m["torque"]) == list(m["part_peaks"]) == list(m["parts_at_peak"]) == [
            "inertial", "coriolis", "gravity", "friction", "rotor", "total"]
    assert list(doc["assumptions"]) == ASSUMPTION_KEYS
    assert doc["assumptions"]["torque_parts"] == ["inertial", "coriolis", "gravity"]  # the report's arm: no drives
    assert [list(c) for c in doc["circle"]] == [["branch", "t", "q", "hand", "path_error", "min_manipulability"]] * 2
    for table in doc["ik"] + [report["errata"]["x_over_c1"]["ik"]]:
        assert list(table) == IK_KEYS and all(list(r) == ROW_KEYS for r in table["solutions"])
    assert list(doc["requirements"]) == ["peak_torque", "rms_torque", "peak_speed", "peak_power", "unit_torque",
                                         "unit_speed"]
    e = report["errata"]
    assert list(e) == list(ERRATA_KEYS)
    for key, sub in ERRATA_KEYS.items():
        if sub is not None:
            assert list(e[key]) == sub, key
    assert all(list(p) == POINT_KEYS and list(p["cramer"]) == CRAMER_KEYS for p in e["theta2"]["points"])
    assert "robot" not in doc["motions"][0] and "traj" not in doc["motions"][0]


def test_results_json_holds_the_records_numbers(computed, report_computed):
    data, doc = computed
    for m, j in zip(data.motions, doc["motions"], strict=True):
        np.testing.assert_array_equal(np.array(j["q"]), m.q)
        np.testing.assert_array_equal(np.array(j["torque"]["total"]), m.torque["total"])
        np.testing.assert_array_equal(np.array(j["peak_tau"]), m.peak_tau)
        assert j["duration"] == m.duration and j["profile"] == m.profile
    np.testing.assert_array_equal(np.array(doc["requirements"]["peak_torque"]), data.requirements.peak_torque)
    via_hand = data.motions[3]
    assert via_hand.points is not None and doc["motions"][3]["branch"] == via_hand.branch == "front-down"
    assert data.motions[2].points is None  # given in joints: no branch in the file
    assert report_computed[1]["errata"]["solution_count"] == [4, 4]


def test_the_records_are_frozen(computed, report_computed):
    data, _ = computed
    for record in (data, data.motions[0], data.ik[0], data.ik[0].solutions[0], data.requirements,
                   report_computed[0].errata,
                   data.sweep, data.circle[0]):
        field = dataclasses.fields(record)[0].name
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(record, field, None)


def test_a_circle_branch_that_fails_is_its_branch_and_error():
    from kinedyn.report.data import CircleRun, to_json

    assert to_json(CircleRun(branch="front-up", error="leaves the workspace")) == {
        "branch": "front-up", "error": "leaves the workspace"}


def test_a_pose_ik_table_has_orientation_residuals_and_a_position_table_not():
    import kinedyn as kd
    from kinedyn.report.data import to_json
    from kinedyn.report.kinematics import ik_table

    rows = to_json(ik_table(kd.rrr(), (1.3, 1.3, 1.3)))["solutions"]
    assert [list(r) for r in rows] == [ROW_KEYS] * 4
    robot = kd.ur5e()
    pose = kd.fk(robot, np.array([0.3, -1.2, 1.4, -0.6, 1.1, 0.2]))
    table = ik_table(robot, pose)
    rows = to_json(table)["solutions"]
    assert all(list(r) == [*ROW_KEYS, "orientation_residual"] for r in rows)
    assert min(r.orientation_residual for r in table.solutions if r.valid) < 1e-9


def test_results_json_names_the_robot_it_was_computed_for(computed):
    """The file says which arm its numbers are for: the robot file's contents, which load back into
    the same arm."""
    from kinedyn.io.config import robot_from_dict

    data, doc = computed
    back = robot_from_dict(doc["robot"])
    q = np.array([0.3, -0.4, 0.9])[: back.dof]
    assert back.dof == data.robot.dof
    np.testing.assert_allclose(kd.fk(back, q), kd.fk(data.robot, q), atol=1e-12)
