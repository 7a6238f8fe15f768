"""A sweep file: which runs to make (a grid or a random design over parameters, motions and
twin options), loaded and checked with the place of every problem, and expanded into cases.

Factor fields:
- abstraction.<axis>.<factor>: an abstraction value 0-100 (the others stay at 50; with any of
  them the MCA is the layer's set on the base parameters, sp7_drake.tuning.maps);
- mca.<dotted field>: a raw number of the MCA parameters (params/classical_mca.yaml), a list
  element as mca.translational.surge.highpass_poles_rad_s[2]; applied after the abstraction;
- plant.time_step_s, plant.loop_model, seed (the sensors' noise): twin options (run: twin).
"""

import dataclasses
import hashlib
import itertools
import json
import math
import pathlib
import re
import sys

import numpy as np

from sp7_drake.config import Problem, is_finite_number
from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mechanism.plant import LOOP_MODELS
from sp7_drake.motion.signal import MAX_TAIL_S
from sp7_drake.tuning.abstraction import FACTORS
from sp7_drake.mca.params import INPUT_AXES

DESIGNS = ("grid", "random")
RUNS = ("mca", "twin")
MAX_CASES = 100_000
"""Most cases a sweep file may ask for."""
TWIN_FIELDS = ("plant.time_step_s", "plant.loop_model", "seed")


@dataclasses.dataclass
class Factor:
    """One swept field: its levels (values for numbers, choices for plant.loop_model) in a
    grid, or range [low, high] (numbers) / choices in a random design."""

    field: str = ""
    values: list[float] = dataclasses.field(default_factory=list)
    choices: list[str] = dataclasses.field(default_factory=list)
    range: list[float] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class SweepSpec:
    """design: grid (every combination of the factors' levels, times every motion) or random
    (samples draws, times every motion; seed fixes them). run: mca (`sp7 mca` per case) or
    twin (the full twin). mca_params: the base MCA file, relative to the sweep file (""
    shipped). motions: built-in scenario names or motion files (native CSV, relative to the
    sweep file). duration_s: cut each motion [s] (0: whole); tail_s: rest after it [s]."""

    design: str = "grid"
    samples: int = 10
    seed: int = 0
    run: str = "mca"
    mca_params: str = ""
    motions: list[str] = dataclasses.field(default_factory=lambda: ["braking"])
    duration_s: float = 0.0
    tail_s: float = 3.0
    factors: list[Factor] = dataclasses.field(default_factory=list)


_ABSTRACTION = re.compile(r"abstraction\.(\w+)\.(\w+)$")
_MCA = re.compile(r"mca\.([\w.]+?)(?:\[(\d+)\])?$")


def mca_field_value(params: ClassicalMcaParams, dotted: str, index: int | None):
    """The value of a dotted field (with an optional list index) of params; KeyError if
    there is no such number."""
    owner = params
    for part in dotted.split("."):
        if not dataclasses.is_dataclass(owner) or part not in {f.name for f in
                                                               dataclasses.fields(owner)}:
            raise KeyError(dotted)
        owner = getattr(owner, part)
    if index is not None:
        if not isinstance(owner, list) or not 0 <= index < len(owner):
            raise KeyError(dotted)
        owner = owner[index]
    if not is_finite_number(owner):
        raise KeyError(dotted)
    return owner


def set_mca_field(params: ClassicalMcaParams, dotted: str, index: int | None, value) -> None:
    *path, name = dotted.split(".")
    owner = params
    for part in path:
        owner = getattr(owner, part)
    if index is None:
        setattr(owner, name, float(value))
    else:
        getattr(owner, name)[index] = float(value)


def _field_problems(i: int, factor: Factor, spec: SweepSpec) -> list[Problem]:
    where = f"factors[{i}]"
    problems = []
    name = factor.field
    text_field = name == "plant.loop_model"
    m_abs, m_mca = _ABSTRACTION.match(name), _MCA.match(name)
    if m_abs:
        if m_abs.group(1) not in INPUT_AXES or m_abs.group(2) not in FACTORS:
            problems.append(Problem(f"{where}.field", f"unknown abstraction value {name!r} "
                                    f"(axes {', '.join(INPUT_AXES)}; {', '.join(FACTORS)})"))
    elif m_mca:
        try:
            mca_field_value(ClassicalMcaParams(), m_mca.group(1),
                            int(m_mca.group(2)) if m_mca.group(2) else None)
        except KeyError:
            problems.append(Problem(f"{where}.field", f"{name!r} is not a number of the MCA "
                                    "parameters (params/classical_mca.yaml)"))
    elif name in TWIN_FIELDS:
        if spec.run != "twin":
            problems.append(Problem(f"{where}.field", f"{name} is a twin option: it needs "
                                    "run: twin"))
    else:
        problems.append(Problem(f"{where}.field", f"unknown field {name!r} (abstraction.AXIS."
                                "FACTOR, mca.FIELD, " + ", ".join(TWIN_FIELDS) + ")"))
    given = [k for k in ("values", "choices", "range") if getattr(factor, k)]
    wanted = ("choices",) if text_field else (("values",) if spec.design == "grid" else ("range",))
    if given != list(wanted):
        problems.append(Problem(where, f"{name or 'a factor'} needs {wanted[0]} (and nothing "
                                f"else) in a {spec.design} design, got {given or 'none'}"))
        return problems
    if text_field:
        bad = [c for c in factor.choices if c not in LOOP_MODELS]
        if bad:
            problems.append(Problem(f"{where}.choices", f"unknown loop models {bad}; known: "
                                    f"{', '.join(LOOP_MODELS)}"))
    elif spec.design == "random" and (len(factor.range) != 2 or
                                      not factor.range[0] < factor.range[1]):
        problems.append(Problem(f"{where}.range", f"needs [low, high] with low < high, "
                                f"got {factor.range}"))
    elif spec.design == "random" and not math.isfinite(factor.range[1] - factor.range[0]):
        problems.append(Problem(f"{where}.range", f"high - low must be a finite number, got "
                                f"{factor.range} (a range wider than {sys.float_info.max:.4g})"))
    levels = factor.values or factor.range
    if m_abs and any(not 0.0 <= v <= 100.0 for v in levels):
        problems.append(Problem(f"{where}.{wanted[0]}", "abstraction values lie in [0, 100]"))
    if name == "seed" and any(v != int(v) or not 0 <= v < 2**63 for v in levels):
        problems.append(Problem(f"{where}.{wanted[0]}", "seeds are integers in [0, 2^63)"))
    if name == "plant.time_step_s" and any(not 1e-4 <= v <= 0.01 for v in levels):
        problems.append(Problem(f"{where}.{wanted[0]}", "plant steps lie in [0.0001, 0.01] s"))
    return problems


def problems_of(spec: SweepSpec) -> list[Problem]:
    problems = []
    if spec.design not in DESIGNS:
        problems.append(Problem("design", f"must be one of {DESIGNS}, got {spec.design!r}"))
        return problems
    if spec.run not in RUNS:
        problems.append(Problem("run", f"must be one of {RUNS}, got {spec.run!r}"))
        return problems
    if not 1 <= spec.samples <= MAX_CASES:
        problems.append(Problem("samples", f"must lie in [1, {MAX_CASES}], got {spec.samples}"))
    if not 0 <= spec.seed < 2**63:
        problems.append(Problem("seed", "must lie in [0, 2^63)"))
    if not spec.motions:
        problems.append(Problem("motions", "needs at least one scenario name or motion file"))
    if not (is_finite_number(spec.duration_s) and 0.0 <= spec.duration_s <= 3600.0):
        problems.append(Problem("duration_s", "must lie in [0, 3600] s"))
    if not (is_finite_number(spec.tail_s) and 0.0 <= spec.tail_s <= MAX_TAIL_S):
        problems.append(Problem("tail_s", f"must lie in [0, {MAX_TAIL_S:g}] s"))
    names = [f.field for f in spec.factors]
    for i, factor in enumerate(spec.factors):
        problems += _field_problems(i, factor, spec)
        if names.count(factor.field) > 1 and names.index(factor.field) != i:
            problems.append(Problem(f"factors[{i}].field", f"{factor.field} is swept twice"))
    if not problems and case_count(spec) > MAX_CASES:
        problems.append(Problem("factors", f"the design has {case_count(spec)} cases, more than "
                                f"{MAX_CASES}"))
    return problems


def case_count(spec: SweepSpec) -> int:
    if spec.design == "random":
        return spec.samples * len(spec.motions)
    count = len(spec.motions)
    for factor in spec.factors:
        count *= len(factor.values or factor.choices)
    return count


def load_sweep(path: str | pathlib.Path) -> SweepSpec:
    from sp7_drake.config import load_typed

    return load_typed(path, SweepSpec, defaults=SweepSpec(), validate=problems_of)


def design_settings(spec: SweepSpec) -> list[dict]:
    """Every case's settings {field: level, ..., "motion": name}, motions outermost."""
    rng = np.random.default_rng(spec.seed)
    if spec.design == "grid":
        levels = [[(f.field, v) for v in (f.choices or [float(x) for x in f.values])]
                  for f in spec.factors]
        combos = [dict(c) for c in itertools.product(*levels)]
    else:
        combos = []
        for _ in range(spec.samples):
            combo = {}
            for f in spec.factors:
                if f.choices:
                    combo[f.field] = f.choices[int(rng.integers(len(f.choices)))]
                elif f.field == "seed":
                    combo[f.field] = float(rng.integers(int(f.range[0]), int(f.range[1]) + 1))
                else:
                    combo[f.field] = float(rng.uniform(*f.range))
            combos.append(combo)
    return [{**combo, "motion": motion} for motion in spec.motions for combo in combos]


def case_id(settings: dict, run: str, base_digest: str, duration_s: float,
            tail_s: float) -> str:
    """A stable name of a case: the hash of everything that decides its result."""
    text = json.dumps({"settings": settings, "run": run, "base": base_digest,
                       "duration_s": duration_s, "tail_s": tail_s}, sort_keys=True)
    return hashlib.sha1(text.encode()).hexdigest()[:16]
