"""Loading typed parameter files: Drake's yaml_load_typed plus errors that name the place.

yaml_load_typed refuses unknown keys but does not say where they are; this module first
walks the YAML node tree against the dataclass schema so that an unknown or mistyped key is
reported as ``FILE:LINE: field 'a.b.c' ...``, then lets Drake load the values, then hands
the result to a validator whose problems are reported with the same field names and lines.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import pathlib
import typing
from collections.abc import Callable
from typing import Any, TypeVar

import yaml

from sp7_drake.bounded_read import read_bounded
from sp7_drake.input_errors import InputFileError

T = TypeVar("T")


def is_finite_number(value) -> bool:
    """True for an int or float (not a bool) that is neither NaN nor infinite: what a
    validator accepts as a number, whatever its unit."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


@dataclasses.dataclass(frozen=True)
class Problem:
    """One thing wrong with a parameter file: the dotted field name and why."""

    field: str
    reason: str


class ParameterError(ValueError):
    """A parameter file (or object) that cannot be used; lists every problem found."""

    def __init__(self, source: str, problems: list[Problem], lines: dict[str, int] | None = None):
        self.source = source
        self.problems = problems
        self.lines = lines or {}
        super().__init__(self._message())

    def _message(self) -> str:
        rows = []
        for p in self.problems:
            line = _line_of(p.field, self.lines)
            where = f"{self.source}:{line}" if line is not None else self.source
            rows.append(f"{where}: field '{p.field}': {p.reason}")
        return "\n".join(rows)


def _line_of(field: str, lines: dict[str, int]) -> int | None:
    """The line of the field or of its closest parent present in the file."""
    name = field
    while name:
        base = name.split("[")[0] if name.endswith("]") else name
        for key in (name, base):
            if key in lines:
                return lines[key]
        name = name.rpartition(".")[0]
    return None


def _field_types(schema: type) -> dict[str, Any]:
    hints = typing.get_type_hints(schema)
    return {f.name: hints[f.name] for f in dataclasses.fields(schema)}


_STANDARD_TAGS = frozenset(f"tag:yaml.org,2002:{kind}" for kind in
                           ("str", "int", "float", "bool", "null", "seq", "map"))
"""The YAML tags a parameter file may carry (explicit or resolved): YAML's own scalar, list
and mapping kinds, never a constructor tag such as !!python/name."""
MAX_YAML_DEPTH = 200
"""Deepest YAML nesting read [levels], block and flow style alike: every schema here nests a
few levels."""
MAX_YAML_BYTES = 256 * 1024
"""Largest parameter file read [bytes]: the shipped ones are below 10 kB."""


def _walk(node: yaml.Node, schema: Any, prefix: str, lines: dict[str, int],
          problems: list[Problem]) -> None:
    """Record the line of every key and report keys the schema does not know, keys given
    twice, tags other than YAML's own and integers beyond 64 bits."""
    if node.tag not in _STANDARD_TAGS:
        problems.append(Problem(prefix or "<root>", f"unknown YAML tag {node.tag!r}"))
        lines.setdefault(prefix or "<root>", node.start_mark.line + 1)
        return
    if dataclasses.is_dataclass(schema):
        if not isinstance(node, yaml.MappingNode):
            what = "a list" if isinstance(node, yaml.SequenceNode) else \
                f"the value {node.value[:40]!r}"
            hint = "" if prefix else (" (a YAML file of `name: value` lines, like the shipped "
                                      "ones; a motion file is passed on its own, not here)")
            problems.append(Problem(prefix or "<root>", f"expected a mapping of fields "
                                    f"(name: value), got {what}{hint}"))
            lines.setdefault(prefix or "<root>", node.start_mark.line + 1)
            return
        known = _field_types(schema)
        seen: set[str] = set()
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                problems.append(Problem(prefix or "<root>", "a key must be a plain name"))
                lines[prefix or "<root>"] = key_node.start_mark.line + 1
                continue
            key = key_node.value
            name = f"{prefix}.{key}" if prefix else key
            if name in lines and key in seen:
                problems.append(Problem(name, f"given twice (lines {lines[name]} and "
                                        f"{key_node.start_mark.line + 1})"))
                continue
            seen.add(key)
            lines[name] = key_node.start_mark.line + 1
            if key not in known:
                problems.append(Problem(name, "unknown field (known: " + ", ".join(known) + ")"))
                continue
            _walk(value_node, known[key], name, lines, problems)
        return
    origin = typing.get_origin(schema)
    if origin is list:
        if not isinstance(node, yaml.SequenceNode):
            problems.append(Problem(prefix, "expected a list"))
            return
        (item_type,) = typing.get_args(schema)
        for i, item in enumerate(node.value):
            name = f"{prefix}[{i}]"
            lines[name] = item.start_mark.line + 1
            _walk(item, item_type, name, lines, problems)
        return
    if schema in (float, int, bool, str):
        if not isinstance(node, yaml.ScalarNode):
            article = "an" if schema.__name__[0] in "aeiou" else "a"
            problems.append(Problem(prefix, f"expected {article} {schema.__name__}, got a "
                                    + ("list" if isinstance(node, yaml.SequenceNode)
                                       else "mapping")))
            return
        if schema is float:
            try:
                value = float(node.value)
            except ValueError:
                problems.append(Problem(prefix, f"not a number: {node.value!r}"))
                return
            if not math.isfinite(value):
                problems.append(Problem(prefix, f"must be finite, got {node.value!r}"))
        elif schema is int:
            try:
                value = int(node.value, 0)
            except ValueError:
                problems.append(Problem(prefix, f"not an integer: {node.value[:40]!r}"))
                return
            if not -2**63 <= value < 2**63:
                problems.append(Problem(prefix, "beyond a 64-bit integer"))
        elif schema is bool and node.value.lower() not in ("true", "false"):
            problems.append(Problem(prefix, f"expected true or false, got {node.value!r}"))


def _nesting(text: str) -> int:
    """The deepest nesting of lists and mappings in a YAML text, block and flow style alike,
    counted on the parser's events (which nest without recursion, unlike the composer), up to
    the first syntax error (which the composer then reports)."""
    depth = deepest = 0
    try:
        for event in yaml.parse(text, Loader=yaml.SafeLoader):
            if isinstance(event, yaml.CollectionStartEvent):
                depth += 1
                deepest = max(deepest, depth)
                if deepest > MAX_YAML_DEPTH:
                    break
            elif isinstance(event, yaml.CollectionEndEvent):
                depth -= 1
    except yaml.YAMLError:
        pass
    return deepest


def load_typed(path: str | pathlib.Path, schema: type[T], *, defaults: T | None = None,
               validate: Callable[[T], list[Problem]] | None = None) -> T:
    """Load ``path`` into ``schema`` (fields missing from the file keep ``defaults``).

    Raises ParameterError naming the file, line and field for a missing or unreadable file,
    YAML syntax errors, unknown keys, wrong types and every problem ``validate`` returns.
    """
    # Imported here, not with the module: the command-line parser uses a parameter module
    # (sp7_drake.vive.params, its device list) that imports this one, and starts without Drake.
    from pydrake.common.yaml import yaml_load_typed

    path = pathlib.Path(path)
    source = str(path)
    try:
        raw = read_bounded(path, MAX_YAML_BYTES)
    except InputFileError as e:
        raise ParameterError(source, [Problem("<file>", f"cannot be read: {e.reason}")]) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        line = 1 + raw[:e.start].count(b"\n")
        raise ParameterError(source, [Problem("<file>", f"not UTF-8 text (byte "
                                              f"0x{raw[e.start]:02x})")],
                             {"<file>": line}) from None
    if _nesting(text) > MAX_YAML_DEPTH:
        raise ParameterError(source, [Problem("<yaml>", f"nests deeper than {MAX_YAML_DEPTH} "
                                              "levels")])
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        lines = {"<yaml>": mark.line + 1} if mark is not None else {}
        raise ParameterError(source, [Problem("<yaml>", f"not valid YAML: {e}")], lines) from e
    lines: dict[str, int] = {}
    problems: list[Problem] = []
    if root is not None:
        _walk(root, schema, "", lines, problems)
    if problems:
        raise ParameterError(source, problems, lines)
    base = copy.deepcopy(defaults) if defaults is not None else schema()
    try:
        value = yaml_load_typed(schema=schema, data=text or "{}", defaults=base) \
            if root is not None else base
    except (RuntimeError, ValueError, TypeError, yaml.YAMLError) as e:
        raise ParameterError(source, [Problem("<root>", str(e))], lines) from e
    if validate is not None:
        problems = validate(value)
        if problems:
            raise ParameterError(source, problems, lines)
    return value
