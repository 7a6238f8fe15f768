"""InverseKinematics: platform_reference (12) -> joint_command (14) + reachability (1).

Discrete at the reference's rate. Each update solves the closed-form IK of the reference
pose; when every leg is reachable within its crank limits the command becomes the 7 joint
angles [rad] followed by their rates [rad/s] (from the Jacobians). Otherwise the last valid
angles are held with zero rates and `reachability` holds a bit mask of the failing legs
(bit i = leg i; 0 = reachable): NaN is never passed on.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from pydrake.systems.framework import LeafSystem

from sp7_drake.mechanism.geometry import LegVectors
from sp7_drake.mechanism.kinematics import (REACHABLE, STATUS_TEXT, hexapod_ik,
                                            inverse_kinematics)
from sp7_drake.mechanism.rates import joint_rates


@njit(cache=True)
def ik_update(legs: LegVectors, reference: np.ndarray, command: np.ndarray,
              reachability: np.ndarray) -> None:
    """One update in place: command (14) holds the previous command and receives the new one,
    reachability (1) the failing-leg bit mask of reference (12)."""
    hexapod = np.zeros(6)
    hexapod[:5] = reference[:5]
    angles = np.empty(6)
    status = np.empty(6, dtype=np.int8)
    hexapod_ik(legs, hexapod, angles, status)
    failing = 0
    for i in range(6):
        if status[i] != REACHABLE:
            failing |= 1 << i
    reachability[0] = failing
    if failing:
        command[7:] = 0.0
        return
    rates = joint_rates(legs, reference[0:6].copy(), reference[6:12].copy(), angles)
    command[:6] = angles
    command[6] = reference[5]
    command[7:] = rates


def ik_command(legs: LegVectors, reference: np.ndarray, held: np.ndarray) -> tuple[np.ndarray, int]:
    """(joint_command (14), failing-leg bit mask) for one platform_reference (12).

    held (14): the previous command, returned (with zero rates) when a leg fails.
    """
    command, reachability = np.array(held, dtype=float), np.zeros(1)
    ik_update(legs, np.ascontiguousarray(reference, dtype=float), command, reachability)
    return command, int(reachability[0])


class InverseKinematics(LeafSystem):
    """Closed-form IK of the SP7 hexapod + seat yaw as a discrete Drake system."""

    def __init__(self, legs: LegVectors, period_s: float, initial_pose: np.ndarray,
                 offset_s: float = 0.0):
        super().__init__()
        self._legs = legs
        joints, status = inverse_kinematics(legs, initial_pose)
        if np.any(status != REACHABLE):
            raise ValueError("initial pose is not reachable: " + ", ".join(
                f"leg {i} {STATUS_TEXT[int(s)]}" for i, s in enumerate(status[0]) if s))
        self._reference = self.DeclareVectorInputPort("platform_reference", 12)
        command = self.DeclareDiscreteState(np.concatenate([joints[0], np.zeros(7)]))
        reachability = self.DeclareDiscreteState(1)
        self.DeclareStateOutputPort("joint_command", command)
        self.DeclareStateOutputPort("reachability", reachability)
        self._command, self._reachability = command, reachability
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, offset_s, self._update)
        # Load the compiled kernels now, not in the first simulated step.
        ik_command(legs, np.r_[initial_pose, np.zeros(6)], np.zeros(14))

    def set_command(self, context, command: np.ndarray) -> None:
        """Presets the joint command (14): angles [rad], rates [rad/s]."""
        context.get_mutable_discrete_state(self._command).set_value(
            np.asarray(command, dtype=float))

    def _update(self, context, discrete_state):
        ik_update(self._legs, self._reference.Eval(context),
                  discrete_state.get_mutable_value(self._command),
                  discrete_state.get_mutable_value(self._reachability))
