"""Section "References": the original report and the textbooks whose methods kinedyn uses."""

from __future__ import annotations

from ..document import Text
from ._page import Page

TITLE = "References"

#: The original report, as the report names it where it first mentions it.
ORIGINAL_REPORT = ("\u201cForward and Inverse kinematics, Dynamics, Trajectory Analysis for an RRR 3 DOF "
                   "Manipulator\u201d, a course project report")

#: (reference, what kinedyn takes from it), in the order the report uses them.
REFERENCES = (
    (f"[1] {ORIGINAL_REPORT}.",
     "The arm, its study (points and motion) and the numbers the section \u201cWhere the original report "
     "differs\u201d checks."),
    ("[2] J. J. Craig, Introduction to Robotics: Mechanics and Control, 3rd ed., Pearson Prentice Hall, "
     "2005.",
     "Modified (Craig) DH parameters and frames (chapter 3), the closed-form inverse kinematics of the "
     "waist-shoulder-elbow arm (chapter 4), the iterative Newton-Euler dynamics (chapter 6) and the cubic "
     "polynomial trajectory (chapter 7)."),
    ("[3] R. Featherstone, Rigid Body Dynamics Algorithms, Springer, 2008.",
     "The recursive Newton-Euler algorithm for inverse dynamics (chapter 5), the route of every torque "
     "in this report."),
    ("[4] B. Siciliano, L. Sciavicco, L. Villani and G. Oriolo, Robotics: Modelling, Planning and "
     "Control, Springer, 2009.",
     "The Lagrange formulation of the dynamics (chapter 7), the route of the closed-form equations of "
     "motion that are checked against the Newton-Euler torques, and trajectory planning (chapter 4)."),
)


def build(page: Page) -> None:
    for ref, use in REFERENCES:
        page.add(Text(f"{ref} {use}"))
