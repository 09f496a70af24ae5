"""Section "References": the textbooks whose methods kinedyn uses, and in the original report's own study that
report."""

from __future__ import annotations

from ..document import Text
from ._page import Page

TITLE = "References"

#: The original report, as the report names it where it first mentions it.
ORIGINAL_REPORT = ("\u201cForward and Inverse kinematics, Dynamics, Trajectory Analysis for an RRR 3 DOF "
                   "Manipulator\u201d, a course project report")

#: key: (reference, what kinedyn takes from it), in the order the report uses them.
REFERENCES = {
    "report": (f"{ORIGINAL_REPORT}.",
               "The arm, its study (points and motion) and the numbers the section \u201cWhere the original "
               "report differs\u201d checks."),
    "craig": ("J. J. Craig, Introduction to Robotics: Mechanics and Control, 3rd ed., Pearson Prentice Hall, 2005.",
              "Modified (Craig) DH parameters and frames (chapter 3), the closed-form inverse kinematics of the "
              "waist-shoulder-elbow arm (chapter 4), the iterative Newton-Euler dynamics (chapter 6) and the "
              "cubic polynomial trajectory (chapter 7)."),
    "featherstone": ("R. Featherstone, Rigid Body Dynamics Algorithms, Springer, 2008.",
                     "The recursive Newton-Euler algorithm for inverse dynamics (chapter 5), the route of every "
                     "torque kinedyn computes."),
    "siciliano": ("B. Siciliano, L. Sciavicco, L. Villani and G. Oriolo, Robotics: Modelling, Planning and "
                  "Control, Springer, 2009.",
                  "The Lagrange formulation of the dynamics (chapter 7), the route of the closed-form equations "
                  "of motion that are checked against the Newton-Euler torques, and trajectory planning "
                  "(chapter 4)."),
}


def cited(study) -> tuple[str, ...]:
    """The keys of :data:`REFERENCES` a study's report lists, in order: the original report only in
    its own study (:attr:`~kinedyn.planning.study.Study.is_report_study`)."""
    return tuple(k for k in REFERENCES if k != "report" or study.is_report_study)


def cite(study, key: str) -> str:
    """``[n]``, the number of reference ``key`` in ``study``'s report."""
    return f"[{cited(study).index(key) + 1}]"


def build(page: Page) -> None:
    for i, key in enumerate(cited(page.study), 1):
        ref, use = REFERENCES[key]
        page.add(Text(f"[{i}] {ref} {use}"))
