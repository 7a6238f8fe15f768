"""FlightGear logs written by its generic protocol (``--generic=file,out,HZ,FILE,PROTOCOL``).

A generic-protocol log has no header: its fields are the ``<chunk>``s of the protocol XML in
order, each written as ``node * factor + offset``. The reader takes the field order,
separator, factors and offsets from the protocol (``--protocol FILE.xml``,
``ReadOptions.protocol``; default ``sp7_drake/data/flightgear_sp7_motion.xml``, shipped
for you to copy into ``$FG_ROOT/Protocol/``) and the meaning of each field from its property
node:

* ``/sim/time/elapsed-sec`` (or ``/sim/time/steady-clock-sec``): time [s];
* ``/accelerations/pilot/{x,y,z}-accel-fps_sec``: specific force at the pilot's eye point in
  body axes x forward, y right, z down [ft/s^2] (about (0, 0, -32.17) at rest);
* ``/orientation/{roll,pitch,heading}-deg``: attitude [deg], aerospace convention;
* body rates p, q, r: ``/fdm/jsbsim/velocities/{p,q,r}-rad_sec`` [rad/s] (JSBSim), used when
  present; else ``/orientation/{roll,pitch,yaw}-rate-degps`` [deg/s], which FlightGear
  defines as the rates of the Euler angles, converted to body rates with the attitude.

Everything is converted to V (x forward, y left, z up) and SI; other chunks are ignored. A
first line that is not numeric (a ``<preamble>`` header) is skipped; a line with another
number of fields than the protocol has chunks is refused at that line.

FlightGear's own logger (``/logging/log`` in the property tree) writes another CSV: a header
``Time`` then each entry's ``<title>`` (its property path when it has none), then per row the
simulated time [s] and each property's value as text (empty when the property does not exist;
a tick that catches up writes identical rows, which are dropped). Its columns are mapped by
title: to the entries' ``<property>`` of the logging XML given as ``--protocol``, else by the
titles alone when they are the property paths (or their unambiguous last parts, e.g.
``x-accel-fps_sec``). Unknown and empty columns are ignored and named once.
"""

from __future__ import annotations

import dataclasses
import math
import os
import pathlib
import xml.etree.ElementTree as ElementTree

import numpy as np

from sp7_drake.bounded_read import read_bounded
from sp7_drake.input_errors import InputFileError, MotionInputError
from sp7_drake.motion.options import ReadOptions
from sp7_drake.motion.recording import Recording, vehicle_recording
from sp7_drake.tables import header_cells, read_columns
from sp7_drake.units import DEG, FOOT

DEFAULT_PROTOCOL = pathlib.Path(__file__).resolve().parents[1] / "data" / \
    "flightgear_sp7_motion.xml"

MAX_PROTOCOL_BYTES = 1024 * 1024
"""Largest protocol XML read [bytes] (FlightGear's own are a few kB)."""
TIME_NODES = ("/sim/time/elapsed-sec", "/sim/time/steady-clock-sec")
FORCE_NODES = tuple(f"/accelerations/pilot/{a}-accel-fps_sec" for a in "xyz")
ATTITUDE_NODES = ("/orientation/roll-deg", "/orientation/pitch-deg", "/orientation/heading-deg")
EULER_RATE_NODES = tuple(f"/orientation/{a}-rate-degps" for a in ("roll", "pitch", "yaw"))
BODY_RATE_NODES = tuple(f"/fdm/jsbsim/velocities/{a}-rad_sec" for a in "pqr")

SEPARATORS = {"newline": "\n", "tab": "\t", "space": " ", "formfeed": "\f",
              "carriagereturn": "\r", "verticaltab": "\v"}


class ProtocolError(InputFileError):
    """A FlightGear protocol XML that cannot be used (FILE: reason)."""


@dataclasses.dataclass(frozen=True)
class Chunk:
    """One field of the log: its property node and the linear map the protocol applied."""

    node: str
    factor: float = 1.0
    offset: float = 0.0


@dataclasses.dataclass(frozen=True)
class Protocol:
    """The output part of a generic protocol: field separator and fields in order."""

    separator: str
    chunks: tuple[Chunk, ...]

    def index(self, node: str) -> int | None:
        nodes = [c.node for c in self.chunks]
        return nodes.index(node) if node in nodes else None


def _xml_root(path: str | os.PathLike) -> ElementTree.Element:
    """The root element of an XML file (Raises ProtocolError naming the file)."""
    raw = read_bounded(path, MAX_PROTOCOL_BYTES, ProtocolError)
    try:
        root = ElementTree.fromstring(raw)
    except (ElementTree.ParseError, ValueError) as e:
        raise ProtocolError(path, None, f"not a readable XML file: {e}") from None
    return root


def read_protocol(path: str | os.PathLike) -> Protocol:
    """Parse a generic protocol XML's <output> (Raises ProtocolError naming the file)."""
    root = _xml_root(path)
    output = root.find("./generic/output")
    if output is None:
        raise ProtocolError(path, None, "no <generic><output> section")
    if (output.findtext("binary_mode") or "").strip().lower() == "true":
        raise ProtocolError(path, None, "binary_mode: only text logs can be read")
    line_sep = (output.findtext("line_separator") or "newline").strip()
    if SEPARATORS.get(line_sep, line_sep) not in ("\n", "\r\n"):
        raise ProtocolError(path, None, f"line_separator {line_sep!r}: only newline-separated "
                            "logs can be read")
    raw_sep = output.findtext("var_separator") or ","
    separator = SEPARATORS.get(raw_sep.strip(), raw_sep)
    if len(separator) != 1 or separator in "\n\r\f\v\"":
        raise ProtocolError(path, None, f"var_separator {raw_sep!r}: a single character other "
                            "than a line break or a quote is needed")
    chunks = []
    for k, chunk in enumerate(output.findall("chunk")):
        node = (chunk.findtext("node") or "").strip()
        if not node:
            raise ProtocolError(path, None, f"chunk {k + 1} has no <node>")
        try:
            factor = float(chunk.findtext("factor") or 1.0)
            offset = float(chunk.findtext("offset") or 0.0)
        except ValueError:
            raise ProtocolError(path, None, f"chunk {k + 1} ({node}): <factor> or <offset> is "
                                "not a number") from None
        if not (math.isfinite(factor) and abs(factor) >= 1e-12 and math.isfinite(offset)):
            raise ProtocolError(path, None, f"chunk {k + 1} ({node}): <factor> must be finite "
                                "and not (nearly) 0, <offset> finite")
        chunks.append(Chunk(node, factor, offset))
    return Protocol(separator, tuple(chunks))


def _require(protocol: Protocol, path, nodes: tuple[str, ...], what: str) -> None:
    missing = [n for n in nodes if protocol.index(n) is None]
    if missing:
        raise ProtocolError(path, None, f"{what} missing: no chunk with the node(s) "
                            + ", ".join(missing))


def read_flightgear(path: str | os.PathLike, options: ReadOptions) -> Recording:
    """Read a FlightGear log, generic-protocol or the logger's CSV, into a Recording in V (see
    the module doc)."""
    header, _ = header_cells(path)
    if header and header[0] == "Time":
        return _read_logging_csv(path, options, header)
    protocol_path = options.protocol or DEFAULT_PROTOCOL
    protocol = read_protocol(protocol_path)
    time_node = next((n for n in TIME_NODES if protocol.index(n) is not None), None)
    if time_node is None:
        raise ProtocolError(protocol_path, None, "time missing: no chunk with the node "
                            + " or ".join(TIME_NODES))
    _require(protocol, protocol_path, FORCE_NODES, "specific force")
    body = all(protocol.index(n) is not None for n in BODY_RATE_NODES)
    if not body:
        _require(protocol, protocol_path, EULER_RATE_NODES, "angular rates")
        _require(protocol, protocol_path, ATTITUDE_NODES, "the attitude (for Euler rates)")
    has_attitude = all(protocol.index(n) is not None for n in ATTITUDE_NODES)
    names = [f"{k}:{c.node}" for k, c in enumerate(protocol.chunks)]
    rate_nodes = BODY_RATE_NODES if body else EULER_RATE_NODES
    wanted = [time_node, *FORCE_NODES, *rate_nodes, *(ATTITUDE_NODES if has_attitude else ())]
    columns = {n: names[protocol.index(n)] for n in wanted}
    table = read_columns(path, list(columns.values()), names=names,
                         delimiter=protocol.separator, exact=True)

    def node(n: str) -> np.ndarray:
        chunk = protocol.chunks[protocol.index(n)]
        return (table.numbers[columns[n]] - chunk.offset) / chunk.factor

    t = node(time_node)
    force = np.column_stack([node(n) for n in FORCE_NODES]) * FOOT
    rates = np.column_stack([node(n) for n in rate_nodes]) * (1.0 if body else DEG)
    attitude = np.column_stack([node(n) for n in ATTITUDE_NODES]) * DEG if has_attitude else None
    frd = dataclasses.replace(options, frame="frd", rates="body" if body else "euler",
                              mount=None)
    return vehicle_recording(path, t, table.lines, force, True, rates, attitude, frd,
                             columns=[f"{n} (field {protocol.index(n) + 1})" for n in wanted],
                             notes=(f"FlightGear protocol {protocol_path}: "
                              + ("body rates p, q, r" if body else
                                 "Euler-angle rates converted to body rates"),))


KNOWN_NODES = (*FORCE_NODES, *BODY_RATE_NODES, *EULER_RATE_NODES, *ATTITUDE_NODES)


def logging_titles(path: str | os.PathLike) -> dict[str, str]:
    """title -> property of the enabled entries of a logging XML's /logging/log (a title
    left out is the property path). Raises ProtocolError naming the file."""
    root = _xml_root(path)
    logs = root.findall(".//logging/log")
    if not logs:
        what = ("a generic protocol (<generic><output>): it describes a generic log, and "
                "this file is the logger's CSV (header 'Time,...'); give its logging XML "
                "or none") if root.find("./generic/output") is not None else \
            "no <logging><log> section"
        raise ProtocolError(path, None, what)
    titles = {}
    for log in logs:
        for entry in log.findall("entry"):
            node = (entry.findtext("property") or "").strip()
            enabled = (entry.findtext("enabled") or "true").strip().lower() != "false"
            if node and enabled:
                titles[(entry.findtext("title") or node).strip()] = node
    return titles


def _property_of_title(title: str) -> str | None:
    """A title that is a known property path, or the unambiguous last part of one."""
    if title in KNOWN_NODES:
        return title
    matches = [n for n in KNOWN_NODES if n.rsplit("/", 1)[-1] == title]
    return matches[0] if len(matches) == 1 else None


def _read_logging_csv(path, options: ReadOptions, header: list[str]) -> Recording:
    titles = logging_titles(options.protocol) if options.protocol is not None else {}
    nodes = {}
    unknown = []
    for title in header[1:]:
        node = titles.get(title) or _property_of_title(title)
        if node in KNOWN_NODES and node not in nodes.values():
            nodes[title] = node
        elif title:
            unknown.append(title)
    cells = read_columns(path, ["Time"], list(nodes))
    empty = [title for title in nodes if not any(c.strip() for c in cells.text[title])]
    for title in empty:
        del nodes[title]
    column_of = {node: title for title, node in nodes.items()}
    source = f"--protocol {options.protocol}" if options.protocol else "its titles"

    def have(group) -> bool:
        return all(n in column_of for n in group)

    body = have(BODY_RATE_NODES)
    rate_nodes = BODY_RATE_NODES if body else EULER_RATE_NODES
    needed = [*FORCE_NODES, *rate_nodes, *([] if body else ATTITUDE_NODES)]
    missing = [n for n in needed if n not in column_of]
    if missing:
        raise MotionInputError(path, 1, (
            "a FlightGear logging CSV without " + ", ".join(missing) + f" (mapped by {source}; "
            + (f"empty columns: {', '.join(empty)}; " if empty else "")
            + (f"not known: {', '.join(unknown)}; " if unknown else "")
            + "--protocol LOGGING.xml maps titles to properties)"))
    attitude_nodes = ATTITUDE_NODES if have(ATTITUDE_NODES) else ()
    wanted = [*needed, *(n for n in attitude_nodes if n not in needed)]
    table = read_columns(path, ["Time", *(column_of[n] for n in wanted)])

    def node(n: str) -> np.ndarray:
        return table.numbers[column_of[n]]

    force = np.column_stack([node(n) for n in FORCE_NODES]) * FOOT
    rates = np.column_stack([node(n) for n in rate_nodes]) * (1.0 if body else DEG)
    attitude = np.column_stack([node(n) for n in ATTITUDE_NODES]) * DEG \
        if attitude_nodes else None
    frd = dataclasses.replace(options, frame="frd", rates="body" if body else "euler",
                              mount=None)
    said = [f"FlightGear logging CSV, columns mapped by {source}"]
    if unknown or empty:
        said.append("ignored: " + ", ".join([*(f"{u} (not known)" for u in unknown),
                                             *(f"{e} (empty)" for e in empty)]))
    return vehicle_recording(path, table.numbers["Time"], table.lines, force, True, rates,
                             attitude, frd, tuple(said), columns=["Time", *(
                                 column_of[n] if column_of[n] == n else f"{column_of[n]} ({n})"
                                 for n in wanted)])
