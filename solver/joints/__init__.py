"""Circular joints (docs/joints.md): chains whose turns may be quarter annuli.

:func:`parse_joints` reads the spec's optional ``chain.joints``; :class:`JointChain`
validates a chain with its joints; :func:`run_joints` decides an entrance start with
certified ball arithmetic; :func:`joint_decision_json` builds the answer's JSON.
"""

from solver.joints.answer import joint_decision_json
from solver.joints.chain import JointChain
from solver.joints.engine import MAX_PREC, JointDecision, run_joints
from solver.joints.spec import parse_joints

__all__ = [
           "MAX_PREC",
           "JointChain",
           "JointDecision",
           "joint_decision_json",
           "parse_joints",
           "run_joints",
]
