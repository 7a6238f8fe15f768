"""The SP7 lab's controller log (`SP7MotionData-*.log`): the real controller's MOTION_DATA
frames as the lab's C# GUI saved them, read as they come.

Layout (data/sp7_controller_logs/README.md): a header line
`#Timestamp,q1,qdot1,qref1,qdotref1,...,q7,qdot7,qref7,qdotref7,p1,pdot1,...,p6,pdot6`,
optionally followed by `, #EpochTimeStampMS`, then one row per frame. Variants, all read:

- the epoch as a column of its own (42 fields), or glued to the last field without a comma
  (the GUI's `bin/Release` build: `...,0,01654100835815` is pdot6 = 0 and the 13-digit epoch
  1654100835815), or absent (the 2018 build: 41 fields, no epoch in the header);
- LF or CRLF line ends, spaces after the commas, numbers like `1.52587890625E-05`;
- a last line cut off mid-row with no line end (the GUI stopped while writing it): dropped,
  and said in `notes`.

Anything else (a field count that fits no variant, a cell that is not a finite number, a
clock that does not increase, a value beyond the Q16.16 range the frame can carry) raises
InputFileError naming the file and the physical line (1 = the header).

Units as the controller sent them: q, qref [rad], qdotref [rad/s]; qdot is rad/s for the
cranks but not for the seat, whose qdot7 is about SEAT_RATE_SCALE x rad/s
(sp7_drake.live.protocol; measured by analyses/identify_drives.py).
"""

from __future__ import annotations

import dataclasses
import os

import numpy as np

from sp7_drake.bounded_read import read_bounded
from sp7_drake.input_errors import InputFileError
from sp7_drake.tables import check_cell

JOINTS = 7
FIELDS = 1 + 4 * JOINTS + 12
"""Fields of a row without the epoch: the clock, q/qdot/qref/qdotref per joint, p/pdot x 6."""
HEADER = ("Timestamp",) + tuple(
    f"{name}{j}" for j in range(1, JOINTS + 1) for name in ("q", "qdot", "qref", "qdotref")
) + tuple(f"{name}{i}" for i in range(1, 7) for name in ("p", "pdot"))
EPOCH = "EpochTimeStampMS"
EPOCH_DIGITS = 13
"""Digits of a millisecond epoch between 2001 and 2286: how a glued epoch is split off."""
MAX_BYTES = 200_000_000
"""Largest log read [bytes] (~60 h at 80 Hz): checked before reading."""
Q16_RANGE = 32768.0
"""|value| a Q16.16 field can carry."""


@dataclasses.dataclass(frozen=True, eq=False)
class ControllerLog:
    """One log, SI where the controller sent SI (module docstring). N frames.

    clock_ms (N,): the controller's clock [ms]; t (N,): [s] from the first frame;
    q, qdot, qref, qdotref (N, 7): joints 1..7 = crank_0..5, seat_yaw; echo_positions,
    echo_velocities (N, 6): MOTION_DATA's positions/velocities (the last target's first 48
    bytes); epoch_ms (N,) or None; lines (N,): physical line of each frame; notes: what the
    reader did beyond reading (e.g. a cut-off last line dropped)."""

    path: str
    clock_ms: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    qref: np.ndarray
    qdotref: np.ndarray
    echo_positions: np.ndarray
    echo_velocities: np.ndarray
    epoch_ms: np.ndarray | None
    lines: np.ndarray
    notes: tuple[str, ...] = ()

    @property
    def t(self) -> np.ndarray:
        return (self.clock_ms - self.clock_ms[0]) / 1000.0

    @property
    def frames(self) -> int:
        return self.clock_ms.shape[0]

    def excerpt(self, start: int, stop: int) -> ControllerLog:
        """Frames [start, stop) as a log of their own (same path and notes)."""
        cut = slice(start, stop)
        return dataclasses.replace(
            self, clock_ms=self.clock_ms[cut], q=self.q[cut], qdot=self.qdot[cut],
            qref=self.qref[cut], qdotref=self.qdotref[cut],
            echo_positions=self.echo_positions[cut], echo_velocities=self.echo_velocities[cut],
            epoch_ms=None if self.epoch_ms is None else self.epoch_ms[cut],
            lines=self.lines[cut])


def _header(path: str, line: str) -> bool:
    """Checks the header line (its physical line is 1); True if it names the epoch."""
    names = [c.strip().lstrip("#").strip() for c in line.split(",")]
    has_epoch = names[-1] == EPOCH
    if has_epoch:
        names = names[:-1]
    if tuple(names) != HEADER:
        wrong = next((i for i, (a, b) in enumerate(zip(names, HEADER)) if a != b),
                     min(len(names), len(HEADER)))
        found = repr(names[wrong]) if wrong < len(names) else "the end of the line"
        expected = repr(HEADER[wrong]) if wrong < len(HEADER) else f"{EPOCH!r} or nothing"
        raise InputFileError(path, 1, f"not an SP7 controller log header: field {wrong + 1} "
                             f"is {found}, expected {expected} (#Timestamp,q1,qdot1,qref1,"
                             f"qdotref1,...,p6,pdot6[, #{EPOCH}])")
    return has_epoch


def _split_row(path: str, number: int, cells: list[str], has_epoch: bool):
    """(41 value cells, epoch cell or None) of one row, or InputFileError."""
    if len(cells) == FIELDS + 1 and has_epoch:
        return cells[:FIELDS], cells[FIELDS]
    if len(cells) == FIELDS:
        if not has_epoch:
            return cells, None
        last = cells[-1]
        if len(last) > EPOCH_DIGITS and last[-EPOCH_DIGITS:].isdigit():
            return cells[:-1] + [last[:-EPOCH_DIGITS]], last[-EPOCH_DIGITS:]
        raise InputFileError(path, number, f"the last field {last[:40]!r} holds no "
                             f"{EPOCH_DIGITS}-digit epoch, which the header announces")
    expected = f"{FIELDS} or {FIELDS + 1}" if has_epoch else f"{FIELDS}"
    raise InputFileError(path, number, f"expected {expected} fields, found {len(cells)}")


def read_controller_log(path: str | os.PathLike) -> ControllerLog:
    """The log at path (module docstring), or InputFileError naming the file and line."""
    shown = os.fspath(path)
    raw = read_bounded(shown, MAX_BYTES)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = 1 + raw[:e.start].count(b"\n")
        raise InputFileError(shown, line, f"not text (byte 0x{raw[e.start]:02x})") from None
    physical = text.split("\n")
    ends_cleanly = text.endswith("\n")
    if ends_cleanly:
        physical.pop()
    if not physical or not physical[0].strip():
        raise InputFileError(shown, 1 if physical else None, "empty: no header line")
    has_epoch = _header(shown, physical[0].rstrip("\r"))
    values, epochs, lines, notes = [], [], [], []
    last = len(physical)
    for number, line in enumerate(physical[1:], start=2):
        line = line.rstrip("\r")
        if not line.strip():
            continue
        cells = [c.strip() for c in line.split(",")]
        try:
            row, epoch = _split_row(shown, number, cells, has_epoch)
            for name, cell in zip(HEADER, row):
                check_cell(shown, number, name, cell)
            if epoch is not None:
                check_cell(shown, number, EPOCH, epoch)
        except InputFileError as e:
            if number == last and not ends_cleanly:   # the logger stopped mid-row
                notes.append(f"line {number}: cut off ({e.reason}; no line end: the logger "
                             "stopped while writing it), dropped")
                continue
            raise
        values.append([float(c) for c in row])
        if epoch is not None:
            epochs.append(float(epoch))
        lines.append(number)
    if not values:
        raise InputFileError(shown, None, "no frames after the header")
    data = np.array(values)
    lines = np.array(lines)
    beyond = np.abs(data[:, 1:]) >= Q16_RANGE
    if beyond.any():
        row, column = np.argwhere(beyond)[0]
        raise InputFileError(shown, int(lines[row]), f"{HEADER[column + 1]} = "
                             f"{data[row, column + 1]!r} lies beyond the +-{Q16_RANGE:g} a "
                             "Q16.16 field carries")
    clock = data[:, 0]
    back = np.flatnonzero(np.diff(clock) <= 0)
    if back.size:
        k = back[0] + 1
        raise InputFileError(shown, int(lines[k]), f"Timestamp does not increase ({clock[k]:g} "
                             f"ms after {clock[k - 1]:g} ms)")
    joints = data[:, 1:1 + 4 * JOINTS].reshape(-1, JOINTS, 4)
    echo = data[:, 1 + 4 * JOINTS:].reshape(-1, 6, 2)
    return ControllerLog(
        path=shown, clock_ms=clock, q=joints[:, :, 0].copy(), qdot=joints[:, :, 1].copy(),
        qref=joints[:, :, 2].copy(), qdotref=joints[:, :, 3].copy(),
        echo_positions=echo[:, :, 0].copy(), echo_velocities=echo[:, :, 1].copy(),
        epoch_ms=np.array(epochs) if has_epoch else None, lines=lines, notes=tuple(notes))
