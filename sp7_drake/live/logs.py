"""CSV files written as a live run goes (memory stays flat however long it runs): numbers
with 17 significant digits like every other CSV of the project, text quoted by csv."""

from __future__ import annotations

import csv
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
