"""Strict reading of a numeric CSV table, with file:line error messages.

Used by the motion readers; knows nothing about motion except that one column
may be a time that must strictly increase.

Rules:
* UTF-8 text (a byte-order mark is ignored), comma separated, csv quoting
  allowed; blank lines are skipped; line numbers are physical lines of the file.
* The first non-blank line is the header. Cells are stripped of surrounding
  whitespace. The header must hold exactly the expected column names, in any
  order: missing, unexpected (e.g. a typo, or a column in other units) and
  duplicate names are errors, so nothing is silently ignored or guessed.
* Every data cell must be a plain decimal number (``-1.5``, ``2e-3``; no
  thousands separators, underscores or hexadecimal) and finite.
* Problems are reported at the first offending line in file order: field count
  and cells first, then (for the whole table) the time column.
"""

from __future__ import annotations

import codecs
import csv
import dataclasses
import io
import os
import re
from collections.abc import Sequence

import numpy as np

from sp7_drake.bounded_read import MAX_INPUT_BYTES, checked_size, read_bounded
from sp7_drake.input_errors import MotionInputError

_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\Z")  # ASCII digits only
_NON_FINITE = re.compile(r"[+-]?(?:nan|inf|infinity)\Z", re.IGNORECASE)


@dataclasses.dataclass(frozen=True, eq=False)
class Table:
    """A parsed table.

    Attributes:
        columns: column names, in the order requested by the caller.
        data: (N, C) float64, columns in ``columns`` order.
        lines: (N,) physical line number of each data row (header = its line).
        ignored: the file's other columns, not read (read_table's ignore_other).
    """

    columns: tuple[str, ...]
    data: np.ndarray
    lines: np.ndarray
    ignored: tuple[str, ...] = ()


def _fmt(x: float) -> str:
    return repr(float(x))


def _unreadable(path, e: OSError) -> MotionInputError:
    """The reader's error for a file that cannot be opened or read."""
    if isinstance(e, FileNotFoundError):
        return MotionInputError(path, None, "file not found")
    if isinstance(e, IsADirectoryError):
        return MotionInputError(path, None, "is a directory, not a file")
    return MotionInputError(path, None, f"cannot read file: {e.strerror or e}")


def header_cells(path, delimiter: str | None = None) -> tuple[list[str], int]:
    """The cells of a file's first non-blank line (stripped of spaces and quotes; delimiter
    sniffed unless given) and its line number, reading no further."""
    checked_size(path, MAX_INPUT_BYTES, MotionInputError)
    try:
        with open(path, encoding="utf-8-sig", errors="replace") as f:
            for number, line in enumerate(f, start=1):
                if line.strip():
                    sep = delimiter or sniff_delimiter(line)
                    cells = [c.strip().strip('"').strip() for c in line.rstrip("\r\n").split(sep)]
                    return cells, number
    except OSError as e:
        raise _unreadable(path, e) from None
    raise MotionInputError(path, None, "file is empty (no header line)")


def _read_text(path) -> str:
    raw = read_bounded(path, MAX_INPUT_BYTES, MotionInputError)
    if raw.startswith(codecs.BOM_UTF8):
        raw = raw[len(codecs.BOM_UTF8) :]
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as e:
        line = 1 + raw[: e.start].count(b"\n")
        raise MotionInputError(path, line, f"not UTF-8 text (byte 0x{raw[e.start]:02x})") from None


def _parse_rows(path, text: str) -> tuple[list[list[str]], list[int]]:
    rows: list[list[str]] = []
    lines: list[int] = []
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        for row in reader:
            if any(cell.strip() for cell in row):
                rows.append(row)
                lines.append(reader.line_num)
    except csv.Error as e:
        raise MotionInputError(path, reader.line_num, f"malformed CSV: {e}") from None
    return rows, lines


def _check_header(path, header: list[str], line: int, expected: Sequence[str],
                  ignore_other: bool = False) -> None:
    seen: set[str] = set()
    for name in header:
        if name in seen:
            raise MotionInputError(path, line, f"duplicate column {name!r}")
        seen.add(name)
    missing = [c for c in expected if c not in seen]
    unexpected = [c for c in header if c not in expected]
    problems = []
    if missing:
        problems.append("missing column(s) " + ", ".join(map(repr, missing)))
    if unexpected and (missing or not ignore_other):
        problems.append(("unexpected" if not ignore_other else "other") + " column(s) "
                        + ", ".join(map(repr, unexpected)))
    if problems:
        wanted = "at least" if ignore_other else "exactly"
        raise MotionInputError(
            path, line, "; ".join(problems) + f" (expected {wanted}: {','.join(expected)})"
        )


def check_cell(path, line: int, name: str, cell: str) -> None:
    """Raise MotionInputError unless cell is a plain, finite decimal number."""
    if not cell:
        raise MotionInputError(path, line, f"column {name!r} is empty")
    if _NON_FINITE.match(cell):
        raise MotionInputError(path, line, f"column {name!r} is not finite: {cell!r}")
    if not _NUMBER.match(cell):
        raise MotionInputError(path, line, f"column {name!r} is not a number: {cell[:40]!r}")
    if not np.isfinite(float(cell)):
        raise MotionInputError(path, line, f"column {name!r} overflows: {cell[:40]!r}")


def _first_bad_cell(path, header: list[str], rows: list[list[str]], lines: list[int]) -> None:
    """Raise at the first bad row or cell in file order (slow path, used only on failure)."""
    for row, line in zip(rows, lines):
        if len(row) != len(header):
            raise MotionInputError(path, line, f"expected {len(header)} fields, found {len(row)}")
        for name, raw in zip(header, row):
            check_cell(path, line, name, raw.strip())


def read_table(
    path: str | os.PathLike,
    columns: Sequence[str],
    time_column: str | None = None,
    min_rows: int = 2,
    ignore_other: bool = False,
) -> Table:
    """Read a CSV file whose header is exactly ``columns`` (any order; with ignore_other,
    at least them: other columns are not read and are named in ``Table.ignored``).

    Args:
        path: the file.
        columns: the expected column names; ``Table.data`` follows this order.
        time_column: a column whose values must strictly increase, or None.
        min_rows: the least number of data rows accepted.

    Raises:
        MotionInputError: for every problem, with the line when there is one.
    """
    columns = tuple(columns)
    text = _read_text(path)
    rows, lines = _parse_rows(path, text)
    if not rows:
        raise MotionInputError(path, None, "file is empty (no header line)")
    header = [cell.strip() for cell in rows[0]]
    _check_header(path, header, lines[0], columns, ignore_other)
    body, body_lines = rows[1:], lines[1:]
    ignored = tuple(c for c in header if c not in columns)
    if ignored:  # only the columns read are parsed (another may hold text)
        for row, line in zip(body, body_lines):
            if len(row) != len(header):
                raise MotionInputError(path, line,
                                       f"expected {len(header)} fields, found {len(row)}")
        keep = [header.index(c) for c in columns]
        body = [[row[i] for i in keep] for row in body]
        header = list(columns)

    data = None
    if all(len(row) == len(header) for row in body):
        try:
            data = np.array(body, dtype=np.float64).reshape(len(body), len(header))
        except ValueError:
            data = None
    # numpy (like float()) also accepts '1_000', non-ASCII digits, 'nan' and
    # 'inf'; the strict per-cell check runs whenever any of these may be present.
    flat = "".join(["".join(row) for row in body])
    strict_needed = data is None or "_" in flat or not flat.isascii()
    if not strict_needed and not np.all(np.isfinite(data)):
        strict_needed = True
    if strict_needed:
        _first_bad_cell(path, header, body, body_lines)
        if data is None:  # every cell passed the strict check but numpy refused one
            raise MotionInputError(path, None, "could not parse the numbers")

    if len(body) < min_rows:
        raise MotionInputError(path, None, f"needs at least {min_rows} data rows, found {len(body)}")

    data = data[:, [header.index(c) for c in columns]]
    body_lines_arr = np.asarray(body_lines, dtype=np.int64)
    if time_column is not None:
        check_increasing(path, data[:, columns.index(time_column)], body_lines_arr)
    return Table(columns=columns, data=data, lines=body_lines_arr, ignored=ignored)


@dataclasses.dataclass(frozen=True, eq=False)
class SelectedColumns:
    """Some columns of a table, by name.

    Attributes:
        numbers: column name -> (N,) float64 values (the numeric columns asked for).
        text: column name -> the N cells as text (the text columns asked for, e.g. ISO time).
        lines: (N,) physical line number of each data row.
    """

    numbers: dict[str, np.ndarray]
    text: dict[str, list[str]]
    lines: np.ndarray


DELIMITERS = (",", ";", "\t", "|")


def sniff_delimiter(line: str) -> str:
    """The most frequent of DELIMITERS in a header line (comma when none occurs)."""
    counts = {d: line.count(d) for d in DELIMITERS}
    best = max(counts, key=lambda d: counts[d])
    return best if counts[best] > 0 else ","


def _is_number(cell: str) -> bool:
    return bool(_NUMBER.match(cell))


def read_columns(
    path: str | os.PathLike,
    numeric: Sequence[str],
    text: Sequence[str] = (),
    *,
    names: Sequence[str] | None = None,
    delimiter: str | None = None,
    min_rows: int = 2,
    exact: bool = False,
) -> SelectedColumns:
    """Read the named columns of a delimited text table; every other column is ignored.

    With ``names`` None the first non-blank line is the header (cells stripped of spaces and
    quotes). With ``names`` given the file has no header: ``names`` names its fields in order,
    and a first line that is not numeric (a preamble) is skipped. The delimiter is sniffed from
    the first line unless given (one of ``DELIMITERS``). With ``;``, tab or ``|`` as the
    delimiter, a decimal comma in a number (``1,25``) is read as a decimal point.

    Every cell of a ``numeric`` column must be a finite plain decimal number; ``text`` columns
    are returned as they are. Raises MotionInputError with the line and column of the first
    problem, or naming the missing columns and the ones the file has. exact: every row must
    have exactly as many fields as the header or ``names`` (else only enough for the columns
    read).
    """
    raw = _read_text(path)
    physical = raw.splitlines()
    lines = [(k + 1, line) for k, line in enumerate(physical) if line.strip()]
    if not lines:
        raise MotionInputError(path, None, "file is empty (no header line)")
    sep = delimiter or sniff_delimiter(lines[0][1])

    def split(line: str) -> list[str]:
        cells = next(csv.reader([line], delimiter=sep))
        cells = [c.strip().strip('"').strip() for c in cells]
        if len(cells) > 1 and cells[-1] == "" and sep == "|":
            cells = cells[:-1]  # X-Plane ends every line with the delimiter
        return cells

    try:
        if names is None:
            header_line, header_text = lines[0]
            header = split(header_text)
            body = lines[1:]
        else:
            header_line, header = None, [str(n) for n in names]
            first = split(lines[0][1])
            body = lines[1:] if not all(_is_number(c.replace(",", ".")) for c in first if c) \
                else lines
            # a log that restarts writes its header again (X-Plane does): skip those lines
            body = [(n, line) for n, line in body if split(line) != header]
    except csv.Error as e:
        raise MotionInputError(path, lines[0][0], f"malformed line: {e}") from None
    wanted = [*numeric, *text]
    seen: set[str] = set()
    for name in header:
        if name in seen and name in wanted:
            raise MotionInputError(path, header_line, f"duplicate column {name!r}")
        seen.add(name)
    missing = [c for c in wanted if c not in seen]
    if missing:
        have = ", ".join(repr(h) for h in header if h)
        raise MotionInputError(path, header_line, "missing column(s) "
                               + ", ".join(map(repr, missing)) + f" (the file has: {have})")
    index = {c: header.index(c) for c in wanted}
    needed = max(index.values()) + 1
    decimal_comma = sep != ","
    rows: list[list[str]] = []
    for line_no, line in body:
        try:
            cells = split(line)
        except csv.Error as e:
            raise MotionInputError(path, line_no, f"malformed line: {e}") from None
        if len(cells) < needed or (exact and len(cells) != len(header)):
            raise MotionInputError(path, line_no, f"expected {len(header)} fields, "
                                   f"found {len(cells)}")
        rows.append(cells)
    row_lines = np.array([line_no for line_no, _ in body], dtype=np.int64)
    numbers = {c: _numeric_column(path, c, [r[index[c]] for r in rows], row_lines,
                                  decimal_comma) for c in numeric}
    texts = {c: [r[index[c]] for r in rows] for c in text}
    if len(body) < min_rows:
        raise MotionInputError(path, None, f"needs at least {min_rows} data rows, "
                               f"found {len(body)}")
    return SelectedColumns(numbers=numbers, text=texts, lines=row_lines)


def _numeric_column(path, name: str, cells: list[str], lines: np.ndarray,
                    decimal_comma: bool) -> np.ndarray:
    """A column's cells as finite floats; the strict per-cell check (plain decimal numbers,
    finite, first problem by line) runs when numpy refuses them or may have been lenient."""
    original = cells
    if decimal_comma:
        cells = [c.replace(",", ".") for c in cells]
    joined = "".join(cells)
    values = None
    if "_" not in joined and joined.isascii():
        try:
            values = np.array(cells, dtype=np.float64)
        except ValueError:
            values = None
    if values is None or not np.all(np.isfinite(values)):
        for cell, shown, line in zip(cells, original, lines):
            try:
                check_cell(path, int(line), name, cell)
            except MotionInputError as e:
                raise MotionInputError(path, e.line, e.reason.replace(repr(cell[:40]),
                                                                      repr(shown[:40]))) from None
    return values


def repeated_rows(path, t: np.ndarray, values: np.ndarray, lines: np.ndarray,
                  what: str = "time") -> tuple[np.ndarray, str | None]:
    """The one policy of every motion reader for time stamps that do not increase:
    (keep mask (K,), note or None). A row that repeats the previous row's stamp and values
    (loggers that write a tick twice) is dropped and counted in the note; a repeated stamp
    with other values, or a stamp that goes back, is refused at its line. values (K, C):
    the row's numbers other than the time."""
    t = np.asarray(t, dtype=float)
    values = np.asarray(values, dtype=float).reshape(len(t), -1)
    repeats = np.flatnonzero(np.diff(t) == 0.0) + 1
    if repeats.size:
        differs = np.any(values[repeats] != values[repeats - 1], axis=1)
        if differs.any():
            k = int(repeats[np.argmax(differs)])
            raise MotionInputError(path, int(lines[k]), (
                f"{what} {_fmt(t[k])} s again, with other values than line "
                f"{int(lines[k - 1])}: which row holds? (rows that repeat a stamp and its "
                "values are dropped)"))
    keep = np.ones(len(t), dtype=bool)
    keep[repeats] = False
    check_increasing(path, t[keep], np.asarray(lines)[keep], what)
    note = (f"{repeats.size} row(s) repeating the previous row's {what} and values dropped"
            if repeats.size else None)
    return keep, note


def check_increasing(path, t: np.ndarray, lines: np.ndarray, what: str = "time") -> None:
    """Raise MotionInputError at the first row whose t does not exceed the previous one."""
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        k = bad[0] + 1
        raise MotionInputError(path, int(lines[k]), f"{what} does not increase "
                               f"({_fmt(t[k])} s after {_fmt(t[k - 1])} s)")
