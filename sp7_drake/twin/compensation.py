"""Motion compensation: the HMD pose relative to the moving platform, two ways, and the view
error of each against the truth.

The VR scene is drawn in the frame C the virtual cabin is attached to, so the renderer needs
X_CH (the head in C), not X_WH. C is the platform frame P by default (reference="platform"),
or the seat frame S after the yaw joint (reference="seat"):

(a) Vive tracker: X_CH = (X_WT_measured X_TC)^-1 X_WH_measured, with the tracker mounted at the
    known X_CT (X_TC = X_CT^-1). For C = S the tracker must be on the seat.
(b) Forward kinematics: X_WP from the 6 measured crank angles (hexapod_fk, Newton-Raphson
    warm-started from the previous solution), X_WS = X_WP X_PS(seat angle) with
    X_PS = (Rz(seat), [0, 0, seat_height]); X_CH = X_WC_fk^-1 X_WH_measured.

View error: |p_CH_est - p_CH_true| [m] and the angle of R_CH_est^T R_CH_true [rad], with
X_CH_true = X_WC_true^-1 X_WH_true. Pose vectors (7) are [x, y, z, qw, qx, qy, qz]
(sp7_drake.vive.device).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from sp7_drake.mechanism.geometry import LegVectors
from sp7_drake.mechanism.kinematics import hexapod_fk
from sp7_drake.vive.device import IDENTITY_POSE, transform_to_pose
from sp7_drake.vive.pose_kernels import (compose, invert_compose, normalized,
                                         rotation_angle_between, rpy_quaternion)

REFERENCES = ("platform", "seat")


def relative_pose(reference_pose: np.ndarray, hmd_pose: np.ndarray) -> np.ndarray:
    """X_CH (7) from X_WC (7) and X_WH (7)."""
    out = np.empty(7)
    invert_compose(normalized(_vector(reference_pose)), _vector(hmd_pose), out)
    return out


def compensate_tracker(tracker_pose: np.ndarray, hmd_pose: np.ndarray, X_CT: RigidTransform
                       ) -> np.ndarray:
    """(a): X_CH (7) from the measured tracker X_WT (7) and HMD X_WH (7) poses."""
    out = np.empty(7)
    _tracker_estimate(_vector(tracker_pose), _vector(hmd_pose),
                      transform_to_pose(X_CT.inverse()), out)
    return out


def seat_in_platform(legs: LegVectors, seat_angle: float) -> RigidTransform:
    """X_PS at the seat joint angle [rad]."""
    return RigidTransform(RotationMatrix.MakeZRotation(seat_angle),
                          np.array([0.0, 0.0, legs.seat_height]))


def compensate_fk(legs: LegVectors, joints: np.ndarray, hmd_pose: np.ndarray, guess: np.ndarray,
                  reference: str = "platform") -> tuple[np.ndarray, np.ndarray, bool]:
    """(b): (X_CH (7), hexapod pose (6) for the next warm start, converged) from joints (7:
    crank_0..5, seat_yaw [rad]) and the previous hexapod pose guess (6)."""
    out = np.empty(7)
    pose, converged = _fk_estimate(legs, _vector(joints), _vector(hmd_pose), _vector(guess),
                                   reference == "seat", out)
    return out, pose, bool(converged)


def view_error(estimate: np.ndarray, truth: np.ndarray) -> tuple[float, float]:
    """(position error [m], orientation error angle [rad]) between two poses (7)."""
    return _view_error(_vector(estimate), _vector(truth))


def _vector(x) -> np.ndarray:
    return np.ascontiguousarray(x, dtype=float)


@njit(cache=True)
def _tracker_estimate(tracker_pose, hmd_pose, X_TC, out) -> None:
    X_WC = np.empty(7)
    compose(normalized(tracker_pose), X_TC, X_WC)
    invert_compose(X_WC, hmd_pose, out)


@njit(cache=True)
def _fk_estimate(legs, joints, hmd_pose, guess, seat_reference, out):
    pose, _, converged = hexapod_fk(legs, joints[:6].copy(), guess)
    X_WC = np.empty(7)
    X_WC[:3] = pose[:3]
    X_WC[3], X_WC[4], X_WC[5], X_WC[6] = rpy_quaternion(pose[3], pose[4], pose[5])
    if seat_reference:
        half = 0.5 * joints[6]
        X_PS = np.array([0.0, 0.0, legs.seat_height, math.cos(half), 0.0, 0.0, math.sin(half)])
        X_WP = X_WC.copy()
        compose(X_WP, X_PS, X_WC)
    invert_compose(X_WC, hmd_pose, out)
    return pose, converged


@njit(cache=True)
def _view_error(estimate, truth):
    d0, d1, d2 = estimate[0] - truth[0], estimate[1] - truth[1], estimate[2] - truth[2]
    return math.sqrt(d0 * d0 + d1 * d1 + d2 * d2), rotation_angle_between(estimate, truth)


@njit(cache=True)
def compensation_update(legs, X_TC, seat_reference, tracker_pose, hmd_pose, joints,
                        true_reference_pose, true_hmd_pose, guess, a, b, error,
                        converged) -> None:
    """One MotionCompensation update in place: guess (6), a (7), b (7), error (4) and
    converged (1) hold the state before the update and receive the state after it."""
    _tracker_estimate(tracker_pose, hmd_pose, X_TC, a)
    estimate = np.empty(7)
    pose, ok = _fk_estimate(legs, joints, hmd_pose, guess, seat_reference, estimate)
    if ok:
        guess[:] = pose
        b[:] = estimate
    truth = np.empty(7)
    invert_compose(normalized(true_reference_pose), true_hmd_pose, truth)
    error[0], error[1] = _view_error(a, truth)
    error[2], error[3] = _view_error(b, truth)
    converged[0] = 1.0 if ok else 0.0


class MotionCompensation(LeafSystem):
    """Both compensations and their view errors, discrete at period_s (first update at t = 0).

    Inputs: `tracker_pose` (7) measured X_WT, `hmd_pose` (7) measured X_WH, `joint_angles` (7)
    measured crank_0..5 and seat_yaw [rad], `true_reference_pose` (7) true X_WC (the platform
    pose X_WP for reference="platform"), `true_hmd_pose` (7) true X_WH.
    Outputs (state output ports): `hmd_in_reference_tracker` (7) X_CH by (a),
    `hmd_in_reference_fk` (7) X_CH by (b), `view_error` (4) = [pos_a m, ang_a rad, pos_b m,
    ang_b rad], `fk_converged` (1): 0 when the last FK solve failed (then (b) holds its last
    value and the warm start is kept).

    X_CT: the tracker frame T in C (X_PT from vive_params.Mounts for C = P). initial_guess:
    hexapod pose (6) for the first FK solve, default the level home pose.
    """

    def __init__(self, legs: LegVectors, X_CT: RigidTransform, period_s: float,
                 initial_guess: np.ndarray | None = None, reference: str = "platform",
                 home_height_m: float = 0.4, offset_s: float = 0.0):
        super().__init__()
        if reference not in REFERENCES:
            raise ValueError(f"reference must be one of {REFERENCES}, got {reference!r}")
        self._legs, self._X_CT, self._reference = legs, X_CT, reference
        guess = np.array([0.0, 0.0, home_height_m, 0.0, 0.0, 0.0]) if initial_guess is None \
            else np.asarray(initial_guess, dtype=float)
        self._tracker = self.DeclareVectorInputPort("tracker_pose", 7)
        self._hmd = self.DeclareVectorInputPort("hmd_pose", 7)
        self._joints = self.DeclareVectorInputPort("joint_angles", 7)
        self._true_ref = self.DeclareVectorInputPort("true_reference_pose", 7)
        self._true_hmd = self.DeclareVectorInputPort("true_hmd_pose", 7)
        self._guess = self.DeclareDiscreteState(guess)
        self._a = self.DeclareDiscreteState(IDENTITY_POSE.copy())
        self._b = self.DeclareDiscreteState(IDENTITY_POSE.copy())
        self._error = self.DeclareDiscreteState(4)
        self._converged = self.DeclareDiscreteState(1)
        self.DeclareStateOutputPort("hmd_in_reference_tracker", self._a)
        self.DeclareStateOutputPort("hmd_in_reference_fk", self._b)
        self.DeclareStateOutputPort("view_error", self._error)
        self.DeclareStateOutputPort("fk_converged", self._converged)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, offset_s, self._update)
        self._X_TC = transform_to_pose(X_CT.inverse())
        compensation_update(legs, self._X_TC, reference == "seat", IDENTITY_POSE, IDENTITY_POSE,
                            np.zeros(7), IDENTITY_POSE, IDENTITY_POSE, guess.copy(),
                            np.empty(7), np.empty(7), np.empty(4),
                            np.empty(1))  # load the compiled kernel while building

    def _update(self, context, discrete_state):
        compensation_update(
            self._legs, self._X_TC, self._reference == "seat", self._tracker.Eval(context),
            self._hmd.Eval(context), self._joints.Eval(context), self._true_ref.Eval(context),
            self._true_hmd.Eval(context), discrete_state.get_mutable_value(self._guess),
            discrete_state.get_mutable_value(self._a), discrete_state.get_mutable_value(self._b),
            discrete_state.get_mutable_value(self._error),
            discrete_state.get_mutable_value(self._converged))
