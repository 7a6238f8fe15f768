"""Reading speed of the motion readers: the lab's X-Plane recording (5186 rows) and a
generated one-hour 100 Hz phone-style log through the column mapping (360 000 rows).

    .venv/bin/python benchmarks/bench_readers.py

Prints the best of three reads per file and the rows read per second, and beside the mapped
read numpy.loadtxt of the same file in the same run (the ratio travels between machines).
"""

import argparse
import pathlib
import tempfile
import time

import numpy as np

from sp7_drake.motion.options import ReadOptions, parse_columns, parse_units
from sp7_drake.motion.readers import read_motion

REPO = pathlib.Path(__file__).resolve().parents[1]


def best_of(n, fn):
    best = np.inf
    for _ in range(n):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def phone_log(path: pathlib.Path, rows: int) -> None:
    t = np.arange(rows) * 10.0
    data = np.column_stack([t, np.zeros(rows), np.zeros(rows), np.ones(rows),
                            np.zeros((rows, 3)), np.full(rows, 87.0)])
    np.savetxt(path, data, delimiter=",", fmt="%.6g", comments="",
               header="Time_ms,Acc_X,Acc_Y,Acc_Z,Gyro_X,Gyro_Y,Gyro_Z,Battery")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=360_000,
                        help="rows of the generated phone-style log (default 360000: 1 h at 100 Hz)")
    args = parser.parse_args()
    xplane = REPO / "examples" / "xplane_flight.csv"
    seconds = best_of(3, lambda: read_motion(xplane, "xplane-sp7"))
    print(f"xplane-sp7  5186 rows: {seconds * 1e3:7.1f} ms ({5186 / seconds:,.0f} rows/s)")
    with tempfile.TemporaryDirectory() as folder:
        log = pathlib.Path(folder) / "phone.csv"
        rows = args.rows
        phone_log(log, rows)
        options = ReadOptions(columns=parse_columns(
            "t=Time_ms,fx=Acc_X,fy=Acc_Y,fz=Acc_Z,wx=Gyro_X,wy=Gyro_Y,wz=Gyro_Z"),
            units=parse_units("time=ms,acceleration=g"))
        seconds = best_of(3, lambda: read_motion(log, "csv", options))
        print(f"csv mapping {rows} rows: {seconds:7.2f} s  ({rows / seconds:,.0f} rows/s)")
        raw = best_of(3, lambda: np.loadtxt(log, delimiter=",", skiprows=1))
        print(f"same run, numpy.loadtxt of the same file (parsing alone, no checks): "
              f"{raw:.2f} s; the reader takes {seconds / raw:.2f}x its time")


if __name__ == "__main__":
    main()
