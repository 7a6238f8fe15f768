"""Fit the Vive device model to the thesis's tables and print the fitted values.

Run: .venv/bin/python analyses/vive_calibration.py [--device tracker|controller|hmd]
Prints, per device, the fitted fields of diagrams/sp7_sensors.yaml (and of
sp7_drake.systems.vive_params.CALIBRATED, which ships them); the fits are described in
sp7_drake/tracking/calibration.py. Deterministic: the same values on every run.
"""

from __future__ import annotations

import argparse
import dataclasses
import pathlib
import time

import yaml

from sp7_drake.systems.vive_params import DeviceParams
from sp7_drake.tracking.calibration import FITTED_FIELDS, calibrate_device
from sp7_drake.tracking.limits import DEVICES

FACTS = pathlib.Path(__file__).resolve().parents[1] / "sp7_drake" / "data" / "vive_tracking.yaml"
DISTORTION_SEEDS = {"tracker": 1, "controller": 2, "hmd": 3}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--device", choices=DEVICES, action="append")
    args = parser.parse_args(argv)
    facts = yaml.safe_load(FACTS.read_text())
    for device in args.device or DEVICES:
        start = time.perf_counter()
        base = DeviceParams(distortion_seed=DISTORTION_SEEDS[device])
        fitted = dataclasses.asdict(calibrate_device(device, base, facts))
        print(f"{device}:  # fitted in {time.perf_counter() - start:.0f} s")
        for name in FITTED_FIELDS:
            print(f"  {name}: {fitted[name]}")


if __name__ == "__main__":
    main()
