"""Search spaces for automatic tuning: a point is a vector of levels in [0, 100].

- abstraction: the layer's 18 values (sp7_drake.tuning.maps), the thesis's parametrisation.
- full: every lever of the layer on its own (38 levels: a gain, four saturation parameters
  and one or two filter scalings per axis), each over the same range and curve as in the
  layer, so that the optimiser may combine them in ways the 18 values cannot.
Both are bounded by the ranges of the layer, where every set is valid, and the point of all
50s is the shipped set.
"""

from __future__ import annotations

import copy
import dataclasses

import numpy as np

from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.tuning.abstraction import CENTRE, HIGHEST, LOWEST, VALUE_NAMES, Abstraction
from sp7_drake.tuning.maps import LEVERS, Lever, abstraction_to_params

SPACES = ("abstraction", "full")


@dataclasses.dataclass(frozen=True)
class SearchSpace:
    name: str
    labels: tuple[str, ...]  # one name per coordinate

    @property
    def dimension(self) -> int:
        return len(self.labels)

    @property
    def centre(self) -> np.ndarray:
        return np.full(self.dimension, CENTRE)

    @property
    def bounds(self) -> tuple[float, float]:
        return LOWEST, HIGHEST

    params_file = "best_params.yaml"
    """The name of `sp7 autotune`'s file of the best set."""

    def params_text(self, params: ClassicalMcaParams, abstraction: Abstraction,
                    origin: str) -> str:
        """The parameter file of params (loadable by `sp7 mca --params`)."""
        from sp7_drake.tuning.params_yaml import params_yaml

        return params_yaml(params, abstraction, origin)

    def to_params(self, x, base: ClassicalMcaParams | None = None) -> ClassicalMcaParams:
        """The MCA parameters of point x (levels clipped into [0, 100])."""
        x = np.clip(np.asarray(x, dtype=float), LOWEST, HIGHEST)
        if self.name == "abstraction":
            return abstraction_to_params(Abstraction.from_vector(x), base)
        params = copy.deepcopy(base if base is not None else ClassicalMcaParams())
        for level, lever in zip(x, _FULL_LEVERS):
            lever.write(params, lever.value_at(float(level)))
        return params


_FULL_LEVERS: tuple[Lever, ...] = tuple(lever for levers in LEVERS.values() for lever in levers)


def search_space(name: str) -> SearchSpace:
    if name == "abstraction":
        return SearchSpace(name, VALUE_NAMES)
    if name == "full":
        return SearchSpace(name, tuple(lever.field for lever in _FULL_LEVERS))
    raise ValueError(f"unknown search space {name!r}; one of {SPACES}")
