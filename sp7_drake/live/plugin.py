"""The game plugin's datagram and the cueing manager's control words (UDP :22608, :22609).

A plugin datagram is little-endian float32s; the lab's X-Plane and MSFS plugins send 19 (76
bytes), of which the cueing manager reads the first 12: t [s], local_ax, local_ay, local_az
[m/s^2, X-Plane's OpenGL local frame], roll, pitch, yaw [deg], P, Q, R [deg/s], groundspeed
[m/s], mass [kg]. Unlike the lab's manager (which reads 48 bytes of whatever arrives), a
datagram here must hold 12 to 19 whole floats, the first 12 finite and the first 10 within
PLUGIN_BOUNDS.

The MSFS plugin (MFS22Plugin) fills the same slots with other quantities (docs/sp7_protocol.md
section 9), read with layout "msfs": the acceleration in the aircraft's body axes
(-ACCELERATION BODY X, ACCELERATION BODY Y, -ACCELERATION BODY Z, converted to m/s^2), bank,
pitch, heading [rad], and ROTATION VELOCITY BODY Z, X, -Y [rad/s]. MSFS's body axes are
left-handed, x right, y up, z forward: ACCELERATION BODY X is positive to the right, Y up, Z
forward; ROTATION VELOCITY BODY X is positive pitching down, so (left-handed) Y is positive
yawing right and Z positive rolling left; bank is positive to the left, pitch positive nose
down (the MSFS SDK's descriptions of these variables). The lab's manager reads both layouts
alike, as degrees, and leaves the attitude unused (protocol notes section 12, item 8); here each
is turned into the MCA's input with its own meaning.

Control words: the first 4 bytes, case-sensitive, trailing bytes ignored (MSFS sends
"CONN\\0"): QUIT, CONN, DISC, STRT, STOP, STAT.
"""

from __future__ import annotations

import dataclasses
import struct

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RollPitchYaw, RotationMatrix

from sp7_drake.frames import rpy_matrix
from sp7_drake.motion.xplane import OGL_TO_ENU, PQR_TO_V
from sp7_drake.units import DEG, REST_SPECIFIC_FORCE

PLUGIN_LAYOUTS = ("xplane", "msfs")
PLUGIN_FLOATS = 19
READ_FLOATS = 12
CONTROL_WORDS = ("QUIT", "CONN", "DISC", "STRT", "STOP", "STAT")
FIELD_NAMES = ("t", "local_ax", "local_ay", "local_az", "roll", "pitch", "heading", "P", "Q",
               "R", "groundspeed", "mass")
PLUGIN_BOUNDS = np.array([1e9] + [1000.0] * 3 + [3600.0] * 3 + [36000.0] * 3)
"""Largest |value| of the first ten fields: time [s]; acceleration [m/s^2] (about 100 g, as
the recording readers); angles [deg] (ten turns); rates [deg/s] (100 turns per second)."""


class DatagramError(ValueError):
    """A plugin datagram or control word that cannot be used (the message is the reason)."""


@dataclasses.dataclass(frozen=True)
class PluginSample:
    t: float                     # [s], monotonic
    acceleration: tuple          # local_ax, local_ay, local_az [m/s^2]
    attitude_deg: tuple          # roll, pitch, yaw [deg]
    rates_deg_s: tuple           # P, Q, R [deg/s]
    groundspeed: float
    mass: float


def decode_plugin(data: bytes) -> PluginSample:
    if len(data) % 4 or not READ_FLOATS * 4 <= len(data) <= PLUGIN_FLOATS * 4:
        raise DatagramError(f"{len(data)}-byte plugin datagram; expected {READ_FLOATS} to "
                            f"{PLUGIN_FLOATS} float32 ({READ_FLOATS * 4}-{PLUGIN_FLOATS * 4} "
                            "bytes)")
    v = np.frombuffer(data, dtype="<f4", count=READ_FLOATS).astype(float)
    if not np.all(np.isfinite(v)):
        bad = int(np.flatnonzero(~np.isfinite(v))[0])
        raise DatagramError(f"plugin value {bad} ({FIELD_NAMES[bad]}) is not finite")
    beyond = np.flatnonzero(np.abs(v[:10]) > PLUGIN_BOUNDS)
    if beyond.size:
        i = int(beyond[0])
        raise DatagramError(f"plugin value {i} ({FIELD_NAMES[i]}) = {v[i]:g} lies beyond any "
                            f"vehicle's motion (|value| <= {PLUGIN_BOUNDS[i]:g})")
    return PluginSample(v[0], tuple(v[1:4]), tuple(v[4:7]), tuple(v[7:10]), v[10], v[11])


def encode_plugin(sample: PluginSample) -> bytes:
    """The 76-byte datagram of the lab's plugins (the last 7 floats zero)."""
    values = [sample.t, *sample.acceleration, *sample.attitude_deg, *sample.rates_deg_s,
              sample.groundspeed, sample.mass] + [0.0] * (PLUGIN_FLOATS - READ_FLOATS)
    return struct.pack(f"<{PLUGIN_FLOATS}f", *values)


def decode_control(data: bytes) -> str:
    word = data[:4].decode("ascii", errors="replace")
    if word not in CONTROL_WORDS:
        raise DatagramError(f"unknown control word {data[:8]!r}; known: "
                            f"{', '.join(CONTROL_WORDS)}")
    return word


# --- the plugin's motion in the MCA's terms -------------------------------------------------
# X-Plane reports its attitude as heading psi (clockwise from north), pitch theta (nose up) and
# roll phi (right wing down) of the aircraft's body axes (forward, right, down) in north, east,
# down: R_NED_FRD = Rz(psi) Ry(theta) Rx(phi). The MCA works in W = east, north, up and
# V = forward, left, up (sp7_drake.motion.xplane), so R_WV = NED_TO_ENU R_NED_FRD FLU_TO_FRD.
NED_TO_ENU = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
FLU_TO_FRD = np.diag([1.0, -1.0, -1.0])


def attitude_rotation(roll_deg: float, pitch_deg: float, heading_deg: float) -> np.ndarray:
    """R_WV (3, 3) of an X-Plane attitude [deg] (W east-north-up, V forward-left-up)."""
    r_ned_frd = rpy_matrix(roll_deg * DEG, pitch_deg * DEG, heading_deg * DEG)
    return NED_TO_ENU @ r_ned_frd @ FLU_TO_FRD


def attitude_angles_deg(r_wv: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, heading) [deg] of R_WV, the inverse of attitude_rotation."""
    r_ned_frd = NED_TO_ENU.T @ r_wv @ FLU_TO_FRD.T
    rpy = RollPitchYaw(RotationMatrix(r_ned_frd)).vector() / DEG
    return float(rpy[0]), float(rpy[1]), float(rpy[2])


# MSFS slots -> V (forward, left, up): acceleration (a_left, a_up, -a_forward) and rates
# (roll left, pitch down, yaw left), the signs worked out in the module docstring.
MSFS_ACCELERATION_TO_V = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
MSFS_RATES_TO_V = np.diag([-1.0, 1.0, 1.0])


def _check_layout(layout: str) -> None:
    if layout not in PLUGIN_LAYOUTS:
        raise ValueError(f"plugin layout must be one of {PLUGIN_LAYOUTS}, got {layout!r}")


def sample_attitude(sample: PluginSample, layout: str = "xplane") -> np.ndarray:
    """R_WV (3, 3) of the attitude a plugin sample carries (fields 4-6)."""
    _check_layout(layout)
    if layout == "xplane":
        return attitude_rotation(*sample.attitude_deg)
    bank, pitch_down, heading = sample.attitude_deg     # [rad] in the MSFS layout
    return attitude_rotation(-bank / DEG, -pitch_down / DEG, heading / DEG)


def vehicle_motion(sample: PluginSample, r_wv: np.ndarray, layout: str = "xplane"
                   ) -> np.ndarray:
    """(6) the MCA's input from a plugin sample: specific force in V [m/s^2] and the angular
    velocity in V [rad/s]. X-Plane: f_V = R_WV^T (a_W + (0, 0, g)) with the world-frame
    acceleration a_W (OpenGL local axes), rates from P, Q, R [deg/s]. MSFS: the body-frame
    acceleration a_V plus gravity's share, f_V = a_V + R_WV^T (0, 0, g), rates [rad/s]."""
    _check_layout(layout)
    gravity = np.array(REST_SPECIFIC_FORCE)
    acceleration = np.asarray(sample.acceleration, dtype=float)
    rates = np.asarray(sample.rates_deg_s, dtype=float)
    if layout == "xplane":
        f_v = r_wv.T @ (OGL_TO_ENU @ acceleration + gravity)
        omega_v = PQR_TO_V @ rates * DEG
    else:
        f_v = MSFS_ACCELERATION_TO_V @ acceleration + r_wv.T @ gravity
        omega_v = MSFS_RATES_TO_V @ rates
    return np.concatenate([f_v, omega_v])


def plugin_sample(t: float, motion: np.ndarray, r_wv: np.ndarray, groundspeed: float = 0.0,
                  mass: float = 0.0, layout: str = "xplane") -> PluginSample:
    """The datagram content a plugin sends for the MCA input motion (6) at attitude R_WV:
    the inverse of vehicle_motion (for emulators and tests)."""
    _check_layout(layout)
    motion = np.asarray(motion, dtype=float)
    gravity = np.array(REST_SPECIFIC_FORCE)
    roll, pitch, heading = attitude_angles_deg(r_wv)
    if layout == "xplane":
        a_w = r_wv @ motion[0:3] - gravity
        return PluginSample(float(t), tuple(OGL_TO_ENU.T @ a_w), (roll, pitch, heading),
                            tuple(PQR_TO_V @ motion[3:6] / DEG), groundspeed, mass)
    a_v = motion[0:3] - r_wv.T @ gravity
    return PluginSample(float(t), tuple(MSFS_ACCELERATION_TO_V.T @ a_v),
                        (-roll * DEG, -pitch * DEG, heading * DEG),
                        tuple(MSFS_RATES_TO_V.T @ motion[3:6]), groundspeed, mass)


def propagate_attitude(r_wv: np.ndarray, omega_v: np.ndarray, dt: float) -> np.ndarray:
    """R_WV after dt [s] of constant body rate omega_v (3) [rad/s]."""
    angle = float(np.linalg.norm(omega_v)) * dt
    if angle == 0.0:
        return r_wv.copy()
    step = RotationMatrix(AngleAxis(angle, np.asarray(omega_v, float) / np.linalg.norm(omega_v)))
    return r_wv @ step.matrix()
