"""The controller's motion generator: from the last accepted target (or home) to a platform
target the drives can follow, every command period.

The goal is the last target pose carried forward by its own twist for at most
EXTRAPOLATION_S (targets arrive at the client's rate, ~60 Hz, the controller runs faster),
then held. The follower moves toward it through the MCA's motion envelope
(sp7_drake.mca.envelope: per pose axis a speed and an acceleration limit, braking in time to
stop inside the box), so every output pose lies inside the box and no step, however large
the jump between two targets, is passed on as a jump. Going home is the same with the zero
pose as the goal.

The seat turns without end stops: the box's yaw limits are the MCA's, so the follower's box
leaves yaw unbounded; an EE target's yaw, carried forward by its twist, stays inside the MCA's
range on the target's own turn (ee_yaw_range), as the session keeps the target itself. A goal marked as a joint target (JOINT_TARGETS) gives the seat what the real
controller gives its seventh axis: the target angle as it arrived, held, with the target's
rate (clipped to the yaw speed limit) to feed forward; its jumps are bounded by the
session's speed check. The hexapod's five axes follow the envelope in either case.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from sp7_drake.mca.envelope import (EnvelopeArrays, envelope_reference, envelope_store,
                                    initial_envelope_state)

EXTRAPOLATION_S = 0.05
"""Longest a target is carried forward by its twist [s] (three client samples at 60 Hz)."""
GOAL_SIZE = 14
"""Goal input: pose (6) [m, rad], twist (6) [m/s, rad/s], the target's arrival time [s], 1.0
if it is a joint target (the seat's angle and rate passed as they came), else 0.0."""
YAW = 5


def goal_vector(pose, twist, arrival_s: float, joint_target: bool = False) -> np.ndarray:
    return np.concatenate([np.asarray(pose, float), np.asarray(twist, float),
                           [arrival_s, 1.0 if joint_target else 0.0]])


def goal_pose(goal: np.ndarray, t: float, ee_yaw_range=(-math.inf, math.inf)) -> np.ndarray:
    """(6) the goal pose at time t [s]: carried forward by the twist for at most
    EXTRAPOLATION_S after arrival; an EE goal's yaw kept in ee_yaw_range (lower, upper)
    [rad] shifted to the whole turn nearest the goal's own yaw."""
    ahead = min(max(t - goal[12], 0.0), EXTRAPOLATION_S)
    pose = goal[0:6] + goal[6:12] * ahead
    if goal[13] == 0.0:
        turn = 2.0 * math.pi * round(goal[YAW] / (2.0 * math.pi))
        pose[YAW] = min(max(pose[YAW], ee_yaw_range[0] + turn), ee_yaw_range[1] + turn)
    return pose


class TargetFollower(LeafSystem):
    """Input `goal` (GOAL_SIZE); output `platform_target` (12: pose [m, rad], twist [m/s,
    rad/s]), discrete at period_s from offset_s [s], starting at initial_pose (6) at rest.

    limits: EnvelopeArrays for one instance (speed, acceleration, lower, upper (1, 6), dt =
    period_s); ee_yaw_range: (lower, upper) [rad] an EE goal's yaw stays in (goal_pose)."""

    def __init__(self, limits: EnvelopeArrays, initial_pose, offset_s: float = 0.0,
                 ee_yaw_range=(-math.inf, math.inf)):
        super().__init__()
        self._limits = limits
        self._ee_yaw_range = (float(ee_yaw_range[0]), float(ee_yaw_range[1]))
        self._goal = self.DeclareVectorInputPort("goal", GOAL_SIZE)
        initial = initial_envelope_state(np.asarray(initial_pose, float)[None, :])[0]
        self._state = self.DeclareDiscreteState(BasicVector(initial))
        self.DeclarePeriodicDiscreteUpdateEvent(limits.dt, offset_s, self._update)
        self.DeclareVectorOutputPort("platform_target", 12, self._output,
                                     {self.discrete_state_ticket(self._state)})
        self._scratch = np.zeros(12)

    def _update(self, context, discrete_state):
        state = context.get_discrete_state(self._state).value().copy()
        goal = self._goal.Eval(context)
        target = np.zeros(12)
        target[0:6] = goal_pose(goal, context.get_time(), self._ee_yaw_range)
        if goal[13] != 0.0:     # the seat as the real controller drives its seventh axis
            target[YAW] = goal[YAW]
        envelope_reference(self._limits, 0, state, target, self._scratch)
        if goal[13] != 0.0:
            speed = self._limits.speed[0, YAW]
            self._scratch[YAW] = goal[YAW]
            self._scratch[6 + YAW] = min(max(goal[6 + YAW], -speed), speed)
        store = state[None, :]
        envelope_store(store, self._scratch[None, :], target[None, :])
        discrete_state.set_value(self._state, store[0])

    def _output(self, context, output):
        output.SetFromVector(context.get_discrete_state(self._state).value()[0:12])


def follower_limits(speed, acceleration, lower, upper, period_s: float) -> EnvelopeArrays:
    """EnvelopeArrays of one follower: per pose axis (6) speed, acceleration, box [SI]
    (infinite bounds allowed: the controller twin's yaw)."""
    def row(values):
        return np.ascontiguousarray(np.asarray(values, float).reshape(1, 6))

    return EnvelopeArrays(row(speed), row(acceleration), row(lower), row(upper),
                          float(period_s))




class EnvelopeFollower:
    """The same motion envelope outside a Diagram: step(target pose (6)) -> (12) pose and
    twist, one call per period (the cueing side's ramp from the controller's zero pose to the
    MCA's reference: within the limits it reproduces the reference exactly)."""

    def __init__(self, limits: EnvelopeArrays, initial_pose):
        self._limits = limits
        self._state = initial_envelope_state(np.asarray(initial_pose, float)[None, :])
        self._out = np.zeros((1, 12))
        self._target = np.zeros((1, 12))

    def step(self, pose) -> np.ndarray:
        self._target[0, 0:6] = pose
        envelope_reference(self._limits, 0, self._state[0], self._target[0], self._out[0])
        envelope_store(self._state, self._out, self._target)
        return self._out[0].copy()
