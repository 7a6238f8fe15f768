"""Axis mapping of the SP7 lab's X-Plane recordings to the vehicle frame V.

Format ("xplane-sp7"): CSV columns ``t_s, ax, ay, az, vroll, vpitch, vyaw``
(see ``examples/README.md``). Units and axes are not stated at the origin;
this module fixes them from the data, as follows.

Chosen mapping
--------------
* ``t_s``: X-Plane simulation time [s] (kept as is: the time base starts at 65.9 s).
* ``ax, ay, az``: the aircraft's acceleration [m/s^2], gravity not included, in
  X-Plane's *local world* OpenGL frame (x east, y up, z south), not in body
  axes (most likely X-Plane's ``local_ax/ay/az``).
* ``vroll, vpitch, vyaw``: body angular rates P, Q, R [deg/s] in X-Plane's
  aircraft convention (x forward, y right, z down: P > 0 right wing down,
  Q > 0 nose up, R > 0 nose right). In V (x forward, y left, z up):
  ``omega_V = (P, -Q, -R) * pi / 180`` [rad/s].
* The world-frame acceleration is rotated into V with the attitude obtained by
  integrating ``omega_V`` (``attitude.integrate_body_rates``). The file holds no
  attitude, so the first sample is taken as level (roll = pitch = 0) and the
  initial heading is fitted so that the nose points along the velocity
  obtained by integrating the acceleration from rest
  (``attitude.fit_heading``; -15.8 deg from east, counter-clockwise, for
  test 3). ``a_V = R_VW @ a_W``. Test 3 starts parked on the runway (69..77 s:
  every rate < 0.7 deg/s, every acceleration < 0.14 m/s^2), but a settling
  pitch wobble in its first 3 s (up to 5.9 deg/s) leaves the parked attitude
  2.9 deg nose down of the first sample's; the start attitude is known to
  about that, which leaks up to ~5 % of one acceleration axis into another
  (e.g. 0.12 m/s^2 into a_z during the 2.3 m/s^2 take-off roll).
* The first row (all zeros, 1.34 s before the second) is kept: it is the
  parked aircraft at the recording's start, and dropping it would move t0.

Evidence (test 3, ``examples/xplane_flight.csv``)
-------------------------------------------------------
1. Take-off roll, t = 93..102 s: (ax, ay, az) = (+2.23, +0.01, +0.63) m/s^2 on
   average, |vyaw| < 3.6 deg/s. ``ax`` cannot be a body lateral axis (2.2
   m/s^2 sideways at ~20 m/s needs ~6 deg/s of steady yaw rate); ``ay`` ~ 0 on
   the ground, so y is vertical and gravity is removed. The lab's live cueing
   code (MSIhub/SP7Communication, src/mcaFilter.cpp) feeds (az, ax, ay + g)
   as (x, y, z) and rotates them with the aircraft attitude: it too treats
   them as world-frame with y up.
2. Rotation, t = 102.5..105 s: vpitch = +5.5 deg/s and ay = +2.3 m/s^2 on
   average: the aircraft pitches nose up while lifting off, so Q > 0 is nose up
   and y is up.
3. Whole flight (the decisive test): with the mapping above, the reconstructed
   body velocity stays within 22 deg of the nose for every airborne sample
   (t > 100 s, median 4.4 deg) at 13..48 m/s, through loops (the pitch rate
   integrates to over 300 deg). Reading the three columns as body axes instead (all
   48 permutations and signs) keeps the velocity within 26 deg of the nose for
   at most 54 % of those samples; with the world frame but any other rate sign
   choice, at most 70 %.
4. Body-frame kinematics after mapping (t > 104 s; a_V = omega x v + dv/dt with
   v ~ (V, 0, 0) gives a_y ~ V r and a_z ~ -V q): corr(a_y, r) = +0.76 and
   corr(a_z, -q) = +0.89, whereas no raw acceleration column correlates with
   any raw rate column by more than 0.47.
"""

from __future__ import annotations

import numpy as np

from sp7_drake.frames import rotation_about_z
from sp7_drake.motion.attitude import fit_heading, integrate_body_rates
from sp7_drake.units import DEG, STANDARD_GRAVITY

XPLANE_SP7_COLUMNS = ("t_s", "ax", "ay", "az", "vroll", "vpitch", "vyaw")
"""Columns of the X-Plane SP7 recording format, in file order."""

OGL_TO_ENU = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
"""X-Plane local OpenGL (x east, y up, z south) -> east, north, up: ``v_enu = OGL_TO_ENU @ v_ogl``."""

PQR_TO_V = np.diag([1.0, -1.0, -1.0])
"""X-Plane body axes (x forward, y right, z down) -> V (x forward, y left, z up)."""


def rates_to_vehicle(pqr_deg_s: np.ndarray) -> np.ndarray:
    """(K, 3) X-Plane body rates P, Q, R [deg/s] -> (K, 3) angular velocity in V [rad/s]."""
    return (np.asarray(pqr_deg_s, dtype=np.float64) @ PQR_TO_V.T) * DEG


def xplane_sp7_kinematics(t: np.ndarray, accel_ogl: np.ndarray, pqr_deg_s: np.ndarray
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One X-Plane SP7 recording in V (see the module docstring): (kinematic acceleration
    (K, 3) [m/s^2], gravity not included; angular velocity (K, 3) [rad/s]; R_WV (K, 3, 3),
    W east-north-up).

    Args:
        t: (K,) time [s], strictly increasing; the recording must start at rest
            and level (parked), as the lab's recordings do.
        accel_ogl: (K, 3) columns ``ax, ay, az``: world-frame acceleration
            [m/s^2], gravity not included, X-Plane local OpenGL axes.
        pqr_deg_s: (K, 3) columns ``vroll, vpitch, vyaw`` [deg/s].
    """
    t = np.asarray(t, dtype=np.float64)
    omega_v = rates_to_vehicle(pqr_deg_s)
    accel_w = np.asarray(accel_ogl, dtype=np.float64) @ OGL_TO_ENU.T
    rot = integrate_body_rates(t, omega_v)  # V -> level start frame, heading unknown
    from scipy.integrate import cumulative_trapezoid  # here: a costly import at start

    velocity_w = cumulative_trapezoid(accel_w, t, axis=0, initial=0.0)  # from rest
    rot = rotation_about_z(fit_heading(rot, velocity_w)) @ rot  # V -> east-north-up
    accel_v = np.einsum("kji,kj->ki", rot, accel_w)  # R^T @ a for every sample
    return accel_v, omega_v, rot


def xplane_sp7_to_vehicle(t: np.ndarray, accel_ogl: np.ndarray, pqr_deg_s: np.ndarray) -> np.ndarray:
    """Map one X-Plane SP7 recording to the MCA's input (arguments as
    ``xplane_sp7_kinematics``): (K, 6) values in ``MOTION_COLUMNS`` order, specific force in
    V [m/s^2] (f_V = R_WV^T (a_W + (0, 0, g))) and angular velocity in V [rad/s]."""
    accel_v, omega_v, rot = xplane_sp7_kinematics(t, accel_ogl, pqr_deg_s)
    gravity_reaction_v = STANDARD_GRAVITY * rot[:, 2, :]  # R^T (0, 0, g)
    return np.concatenate([accel_v + gravity_reaction_v, omega_v], axis=1)
