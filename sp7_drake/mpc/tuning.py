"""The tuning abstraction layer for the model-predictive cueing: the same 18 values (per input
axis intensity, smoothness, truthfulness, 0-100; sp7_drake.tuning.abstraction) mapped onto the
MPC's weights, so that a value means for the MPC what it means for the classical MCA.

- intensity -> perceived.<channel> (surge fx, sway fy, heave fz, roll wx, pitch wy, yaw wz):
  how hard the MPC tries to reproduce the axis's perceived motion against the washout terms
  (the classical layer's scaling gain: how strongly the motion is cued). x0.2 at 0, x5 at 100.
- smoothness -> axes.<axis>.effort: the weight on the axis's input accelerations (surge and
  sway: also the tilt's), so a smooth set spends less acceleration on a cue and moves more
  softly. x0.1 at 0, x1000 at 100: the shipped effort is a regulariser, three orders below
  the perceived terms, and only from about x100 on does it shape the motion.
- truthfulness -> axes.<axis>.washout: the pull back to neutral of the axis's states (surge
  and sway: also the tilt that sustains their specific force; roll and pitch: the onset
  rotation; yaw: the seat), the MPC's counterpart of the high-pass cut-offs: a truthful set
  keeps more of a sustained motion. x5 at 0, x0.2 at 100.

Each lever follows sp7_drake.tuning.maps's curve (log-linear through its anchors at 0, 50 and
100, the 50 anchor the base value), so 50 everywhere is the base set. Never moved: the horizon
(one for all axes, and it sets the cost per sample), the prediction, the solver settings and
every hard limit (the box, the envelope, the tilt's perception thresholds): the MPC's safety
does not depend on its tuning.
"""

from __future__ import annotations

import copy
import dataclasses

import numpy as np

from sp7_drake.mpc.params import AXIS_NAMES, MpcParams
from sp7_drake.tuning.abstraction import HIGHEST, LOWEST, VALUE_NAMES, Abstraction

AXIS_CHANNEL = {"surge": "fx", "sway": "fy", "heave": "fz", "roll": "wx", "pitch": "wy",
                "yaw": "wz"}
"""The perceived channel each input axis cues."""
INTENSITY = (0.2, 1.0, 5.0)
SMOOTHNESS = (0.1, 1.0, 1000.0)
TRUTHFULNESS = (5.0, 1.0, 0.2)
"""Factors on the base weight at the values 0, 50 and 100."""


def factor_at(level: float, anchors: tuple[float, float, float]) -> float:
    """The factor of a value in [0, 100] (clipped) on the log-linear curve through anchors."""
    t = float(np.clip(level, LOWEST, HIGHEST))
    low, centre, high = anchors
    if t <= 50.0:
        return centre * (low / centre) ** ((50.0 - t) / 50.0)
    return centre * (high / centre) ** ((t - 50.0) / 50.0)


def abstraction_to_mpc(abstraction: Abstraction, base: MpcParams | None = None) -> MpcParams:
    """The MPC parameters the 18 values stand for (base: the set at 50, default the shipped
    one; its fields that no value moves are kept)."""
    params = copy.deepcopy(base if base is not None else MpcParams())
    reference = base if base is not None else MpcParams()
    for axis in AXIS_NAMES:
        channel = AXIS_CHANNEL[axis]
        setattr(params.perceived, channel, getattr(reference.perceived, channel)
                * factor_at(abstraction.value(axis, "intensity"), INTENSITY))
        mine, theirs = getattr(params.axes, axis), getattr(reference.axes, axis)
        mine.effort = theirs.effort * factor_at(abstraction.value(axis, "smoothness"),
                                                SMOOTHNESS)
        mine.washout = theirs.washout * factor_at(abstraction.value(axis, "truthfulness"),
                                                  TRUTHFULNESS)
    return params


@dataclasses.dataclass(frozen=True)
class MpcSearchSpace:
    """The autotuner's space for the MPC (sp7_drake.tuning.autotune): the 18 abstraction
    values, each moving one weight (so the layer's levers and its values are the same
    space); base: the set at the centre."""

    base: MpcParams = dataclasses.field(default_factory=MpcParams)
    name: str = "abstraction"
    labels: tuple[str, ...] = VALUE_NAMES
    params_file: str = "best_mpc.yaml"

    @property
    def dimension(self) -> int:
        return len(self.labels)

    @property
    def centre(self) -> np.ndarray:
        return np.full(self.dimension, 50.0)

    @property
    def bounds(self) -> tuple[float, float]:
        return LOWEST, HIGHEST

    def to_params(self, x) -> MpcParams:
        x = np.clip(np.asarray(x, dtype=float), LOWEST, HIGHEST)
        return abstraction_to_mpc(Abstraction.from_vector(x), self.base)

    def params_text(self, params: MpcParams, abstraction: Abstraction, origin: str) -> str:
        return mpc_params_yaml(params, abstraction, origin)


def mpc_params_yaml(params: MpcParams, abstraction: Abstraction, origin: str) -> str:
    """The YAML text of params (loadable by --mpc-params; every float reads back the same),
    headed by the abstraction values it was made from, as comments."""
    from pydrake.common.yaml import yaml_dump_typed

    from sp7_drake.tuning.abstraction import abstraction_yaml

    values = "\n".join(f"#   {row}" for row in abstraction_yaml(abstraction).splitlines()
                       if not row.startswith("#"))
    header = (f"# MPC cueing parameters from {origin}, the tuning abstraction layer's values:\n"
              f"{values}\n# Units and meaning of every field: params/mpc.yaml.\n")
    return header + yaml_dump_typed(params)
