"""SP7's mechanism geometry: one typed parameter set and the derived leg vectors.

Frames: W the base (origin on the floor under the platform centre, z up; the crank axes lie
in the plane z = crank_axis_height_m), P the moving platform (origin at the centre of the
anchor circle, z along the platform normal), S the seat after the yaw joint.

Legs i = 0..5 in order of increasing base angle: the base pairs sit at pair_angles_deg +-
base_pair_half_spacing_deg, the platform pairs 60 deg further round (+- the platform half
spacing); leg i joins the base crank at base angle phi_i to the nearest platform anchor, so
legs (0, 1), (2, 3), (4, 5) share a platform pair. Each crank arm points, at angle 0, along
the base circle's tangent toward its platform anchor ("cranks tangent"); its rotation axis is
horizontal and radial, and a positive crank angle lifts the tip. The rod length is the one
that makes every crank horizontal (angle 0) at the home pose (level, height home_height_m).
"""


import dataclasses
import math
from typing import NamedTuple

import numpy as np

LEG_COUNT = 6


@dataclasses.dataclass
class MassProperties:
    """Masses [kg] and the platform's inertia; rods are slender cylinders, cranks bars."""

    platform_and_person_kg: float = 150.0
    platform_inertia_kg_m2: list[float] = dataclasses.field(
        default_factory=lambda: [12.0, 12.0, 8.0])  # about P's x, y, z at the platform origin
    seat_kg: float = 10.0
    crank_kg: float = 1.5
    rod_kg: float = 1.0
    rod_radius_m: float = 0.015


@dataclasses.dataclass
class Sp7Geometry:
    """Dimensions of the 6RSS-R platform [m, deg]. See analyses/geometry_synthesis.py."""

    base_radius_m: float = 0.50
    platform_radius_m: float = 0.30
    crank_length_m: float = 0.25
    pair_angles_deg: list[float] = dataclasses.field(default_factory=lambda: [0.0, 120.0, 240.0])
    base_pair_half_spacing_deg: float = 10.0
    platform_pair_half_spacing_deg: float = 10.0
    crank_axis_height_m: float = 0.0
    home_height_m: float = 0.401
    crank_limits_deg: list[float] = dataclasses.field(default_factory=lambda: [-80.0, 80.0])
    seat_height_m: float = 0.10  # seat frame S above the platform frame P along its normal
    mass: MassProperties = dataclasses.field(default_factory=MassProperties)


class LegVectors(NamedTuple):
    """The geometry as arrays (SI), what the kinematics runs on.

    base_points (6, 3): crank-axis point B_i in W [m]; arm_directions (6, 3): unit arm
    direction h_i at crank angle 0; crank_axes (6, 3): unit rotation axis k_i = h_i x z;
    anchors (6, 3): ball-joint centre p_i in P [m]; crank, rod: lengths [m];
    lower, upper: crank angle limits [rad].
    """

    base_points: np.ndarray
    arm_directions: np.ndarray
    crank_axes: np.ndarray
    anchors: np.ndarray
    crank: float
    rod: float
    lower: float
    upper: float
    platform_radius: float
    seat_height: float


def leg_angles_deg(g: Sp7Geometry) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(base angle phi_i, platform anchor angle psi_i, arm side sigma_i = +-1) per leg."""
    phi, psi, side = [], [], []
    for k, a in enumerate(g.pair_angles_deg):
        nxt = g.pair_angles_deg[(k + 1) % len(g.pair_angles_deg)]
        # leg at the pair's + side reaches forward (counter-clockwise) to the platform pair
        # between this base pair and the next; the next pair's - side reaches back to it.
        phi += [a + g.base_pair_half_spacing_deg, nxt - g.base_pair_half_spacing_deg]
        mid = a + 60.0
        psi += [mid - g.platform_pair_half_spacing_deg, mid + g.platform_pair_half_spacing_deg]
        side += [1.0, -1.0]
    order = np.argsort(np.mod(phi, 360.0), kind="stable")
    return (np.mod(np.array(phi), 360.0)[order], np.mod(np.array(psi), 360.0)[order],
            np.array(side)[order])


def leg_vectors(g: Sp7Geometry) -> LegVectors:
    """The arrays of g; the rod length follows from the home pose (all cranks at 0)."""
    phi, psi, side = (np.radians(v) if i < 2 else v for i, v in enumerate(leg_angles_deg(g)))
    radial = np.column_stack([np.cos(phi), np.sin(phi), np.zeros(6)])
    tangent = np.column_stack([-np.sin(phi), np.cos(phi), np.zeros(6)])
    base = g.base_radius_m * radial + np.array([0.0, 0.0, g.crank_axis_height_m])
    arm = side[:, None] * tangent
    axes = np.cross(arm, np.array([0.0, 0.0, 1.0]))
    anchors = g.platform_radius_m * np.column_stack([np.cos(psi), np.sin(psi), np.zeros(6)])
    home_anchor = anchors + np.array([0.0, 0.0, g.home_height_m])
    rods = np.linalg.norm(home_anchor - (base + g.crank_length_m * arm), axis=1)
    if np.ptp(rods) > 1e-12:
        raise ValueError(f"legs are not alike (rod lengths {rods}): check the pair angles")
    lo, hi = g.crank_limits_deg
    return LegVectors(base, arm, axes, anchors, g.crank_length_m, float(rods[0]),
                      math.radians(lo), math.radians(hi), g.platform_radius_m, g.seat_height_m)
