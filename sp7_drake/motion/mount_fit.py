"""How a device sits in the vehicle, from its own data (`--mount auto`): the tilt from the
specific force while the vehicle stands still at the start, the heading from the direction
of the first sustained horizontal acceleration (a vehicle pulls away forwards).

R_VD (v_V = R_VD v_D) = heading about the vehicle's vertical after the tilt that puts the
still specific force (gravity's reaction, "up") on +z. scipy's Rotation.align_vectors gives
the smallest rotation for the tilt.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.spatial.transform import Rotation

STILL_S = 2.0
"""The start taken as standing still [s]."""
SUSTAINED_ACCELERATION = 1.0
"""A horizontal acceleration above this [m/s^2] ..."""
SUSTAINED_S = 0.5
"""... for this long [s] (its moving mean) gives the heading."""


@dataclasses.dataclass(frozen=True)
class FittedMount:
    r_vd: np.ndarray          # (3, 3)
    rpy_deg: tuple[float, float, float]   # the same as --mount R,P,Y (Drake RollPitchYaw)
    heading_from_s: float | None          # where the heading came from [s]; None: not found

    def option(self) -> str:
        return ",".join(f"{v:.0f}" for v in self.rpy_deg)


def tilt_to_up(up_d: np.ndarray) -> np.ndarray:
    """The smallest rotation R with R @ up_d along +z."""
    rotation, _ = Rotation.align_vectors([[0.0, 0.0, 1.0]], [np.asarray(up_d, float)])
    return rotation.as_matrix()


def rpy_deg(r_vd: np.ndarray) -> tuple[float, float, float]:
    """--mount's R,P,Y [deg] of R_VD (Drake RollPitchYaw, x-y-z extrinsic)."""
    from pydrake.math import RollPitchYaw, RotationMatrix

    rpy = RollPitchYaw(RotationMatrix(np.asarray(r_vd, float))).vector()
    return tuple(float(math.degrees(v)) for v in rpy)


def fit_mount(t: np.ndarray, force_d: np.ndarray) -> FittedMount:
    """The mount of a device whose specific force force_d (K, 3) [m/s^2] at times t (K,) [s]
    starts with STILL_S of standing still. ValueError when the start holds no gravity."""
    t = np.asarray(t, float)
    force_d = np.asarray(force_d, float)
    still = t <= t[0] + STILL_S
    up = force_d[still].mean(axis=0)
    if np.linalg.norm(up) < 0.5 * 9.80665:
        raise ValueError(f"--mount auto: the first {STILL_S:g} s hold no gravity "
                         f"(|f| = {np.linalg.norm(up):.2f} m/s^2): it needs the specific force "
                         "(acceleration with g) of a vehicle standing still at the start")
    tilt = tilt_to_up(up)
    levelled = force_d @ tilt.T
    horizontal = levelled[:, :2]
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    window = max(1, int(round(SUSTAINED_S / dt)))
    kernel = np.ones(window) / window
    mean = np.column_stack([np.convolve(horizontal[:, j], kernel, mode="valid")
                            for j in range(2)])
    strong = np.flatnonzero((np.linalg.norm(mean, axis=1) > SUSTAINED_ACCELERATION)
                            & (t[:len(mean)] > t[0] + STILL_S))
    if not strong.size:
        return FittedMount(tilt, rpy_deg(tilt), None)
    k = int(strong[0])
    direction = mean[k]
    heading = math.atan2(direction[1], direction[0])   # of the forward acceleration
    turn = Rotation.from_euler("z", -heading).as_matrix()
    r_vd = turn @ tilt
    return FittedMount(r_vd, rpy_deg(r_vd), float(t[k]))
