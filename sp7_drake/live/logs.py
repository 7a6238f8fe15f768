"""CSV files written as a live run goes (memory stays flat however long it runs): numbers
with 17 significant digits like every other CSV of the project, text quoted by csv; and a
per-second limit on how many lines of a kind (rejections under a flood) are written one by
one."""

from __future__ import annotations

import csv
import math
import pathlib


def _cell(value) -> str:
    if isinstance(value, float):
        return format(value, ".17g")
    return str(value)


class CsvStream:
    """One CSV file: a header, then a row per `row(...)` call; flushed every flush_rows."""

    def __init__(self, path: pathlib.Path, columns, flush_rows: int = 200):
        self._file = open(path, "w", newline="")
        self._writer = csv.writer(self._file)
        self._writer.writerow(columns)
        self._width = len(columns)
        self._pending = 0
        self._flush_rows = flush_rows
        self.rows = 0

    def row(self, values) -> None:
        values = list(values)
        if len(values) != self._width:
            raise ValueError(f"{len(values)} values for {self._width} columns")
        self._writer.writerow([_cell(v) for v in values])
        self.rows += 1
        self._pending += 1
        if self._pending >= self._flush_rows:
            self._file.flush()
            self._pending = 0

    def close(self) -> None:
        self._file.close()


def event_columns():
    return ("t", "kind", "detail", "source")


def endpoint_text(source) -> str:
    return f"{source[0]}:{source[1]}" if source else ""


class PerSecondLimit:
    """At most per_second allowed calls in each whole second of t; the others are counted
    and, once their second has ended (or at finish), handed out as (second, count)."""

    def __init__(self, per_second: int):
        self._per_second = per_second
        self._second = None
        self._allowed = 0
        self._unlogged = 0
        self.unlogged_total = 0
        self._pending: list[tuple[int, int]] = []

    def allow(self, t: float) -> bool:
        second = math.floor(t)
        if second != self._second:
            if self._unlogged:
                self._pending.append((self._second, self._unlogged))
            self._second, self._allowed, self._unlogged = second, 0, 0
        if self._allowed < self._per_second:
            self._allowed += 1
            return True
        self._unlogged += 1
        self.unlogged_total += 1
        return False

    def take(self, finish: bool = False) -> list[tuple[int, int]]:
        """The (second, count) of the seconds ended so far (with finish, the present one
        too), each handed out once."""
        if finish and self._unlogged:
            self._pending.append((self._second, self._unlogged))
            self._unlogged = 0
        out, self._pending = self._pending, []
        return out

    def summary_rows(self, finish: bool = False) -> list[list]:
        """events.csv rows (t, kind, detail, source) that sum up, per second ended so far (with
        finish, the present one too), the rejections counted but not logged one by one."""
        return [[float(second + 1), "rejected", f"{count} more datagrams rejected in "
                 f"[{second}, {second + 1}) s, not logged one by one (at most "
                 f"{self._per_second} a second are)", ""]
                for second, count in self.take(finish)]
