"""Fit the Vive device model to the thesis's tables and print the fitted values.

Run: .venv/bin/python analyses/vive_calibration.py [--device tracker|controller|hmd] [--static-only]
Prints, per device, the fitted fields of params/sp7_sensors.yaml (and of
sp7_drake.vive.params.CALIBRATED, which ships them); the fits are described in
sp7_drake/tracking/calibration.py. Deterministic: the same values on every run.
"""

from __future__ import annotations

import argparse
import dataclasses
import time

from sp7_drake.vive.params import CALIBRATED, DEVICES, DeviceParams
from sp7_drake.tracking.calibration import FITTED_FIELDS, calibrate_device, fit_static
from sp7_drake.tracking.evaluate import thesis_facts


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--device", choices=DEVICES, action="append",
                        help="a device to fit (repeatable; default: all three)")
    parser.add_argument("--static-only", action="store_true",
                        help="fit only the static tables' fields (4.3, 4.5): seconds, not a "
                             "minute per device (a smoke run)")
    args = parser.parse_args(argv)
    facts = thesis_facts()
    for device in args.device or DEVICES:
        start = time.perf_counter()
        # The distortion map is the installation's (not fitted): keep the shipped one.
        base = DeviceParams(distortion_seed=CALIBRATED[device]["distortion_seed"])
        if args.static_only:
            fitted = dataclasses.asdict(fit_static(
                base, facts["static_precision_table_4_3"][device],
                facts["static_accuracy_table_4_5"][device]))
        else:
            fitted = dataclasses.asdict(calibrate_device(device, base, facts))
        print(f"{device}:  # fitted in {time.perf_counter() - start:.0f} s")
        for name in FITTED_FIELDS:
            print(f"  {name}: {fitted[name]}")


if __name__ == "__main__":
    main()
