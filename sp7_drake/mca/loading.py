"""Reading MCA parameter files (diagrams/*.yaml) into ClassicalMcaParams."""

from __future__ import annotations

import pathlib

from sp7_drake.config import load_typed
from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mca.validate import problems_of


def load_mca_params(path: str | pathlib.Path,
                    defaults: ClassicalMcaParams | None = None) -> ClassicalMcaParams:
    """Parameters from a YAML file; fields it leaves out keep ``defaults`` (the shipped
    defaults when None). Raises ParameterError naming file, line and field."""
    return load_typed(path, ClassicalMcaParams,
                      defaults=defaults if defaults is not None else ClassicalMcaParams(),
                      validate=problems_of)
