"""Perceived cueing of the shipped MCA on every built-in scenario and the lab's X-Plane
recording: per channel the normalised perceived-error RMS and the correlation (vehicle against
platform, the judge of sp7_drake.perception, Young & Oman models), and the overall score.

The platform motion is the MCA's reference (the batch path); `sp7 simulate` judges the
plant's true pose the same way.

    .venv/bin/python analyses/perceived_cueing.py [--model young_oman|telban_cardullo]
"""

from __future__ import annotations

import argparse
import dataclasses
import pathlib
import time

import numpy as np

from sp7_drake.mca.batch import run_batch
from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mechanism.geometry import Sp7Geometry
from sp7_drake.motion.readers import read_motion
from sp7_drake.motion.scenarios import list_scenarios, make_scenario
from sp7_drake.motion.signal import resample
from sp7_drake.perception.judge import judge_cueing
from sp7_drake.perception.models import CHANNELS
from sp7_drake.perception.params import MODELS, PerceptionParams

REPO = pathlib.Path(__file__).resolve().parents[1]


def inputs(fs: float) -> dict[str, np.ndarray]:
    """Every scenario and the X-Plane recording at fs [Hz]."""
    out = {i.name: make_scenario(i.name, fs).values for i in list_scenarios()}
    out["xplane_test3"] = resample(read_motion(REPO / "examples" / "xplane_flight.csv",
                                               "xplane-sp7"), fs).values
    return out


def perceived_table(params: ClassicalMcaParams, perception: PerceptionParams) -> list[dict]:
    """One row per input: {input, score, <channel>_nrmse, <channel>_r, seconds}."""
    seat = Sp7Geometry().seat_height_m
    rows = []
    for name, motion in inputs(params.sample_rate_hz).items():
        start = time.perf_counter()
        reference = run_batch(params, motion).platform_reference[0]
        t = np.arange(len(motion)) * params.dt
        block = judge_cueing(perception, t, motion, reference[:, :6], seat).block
        row = {"input": name, "score": block["overall_score_percent"],
               "seconds": time.perf_counter() - start, "duration_s": len(motion) * params.dt}
        for channel in CHANNELS:
            m = block["channels"][channel]
            row[f"{channel}_nrmse"] = m["normalised_rms_error"]
            row[f"{channel}_r"] = m["correlation"]
        rows.append(row)
    return rows


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", choices=MODELS, default="young_oman")
    args = parser.parse_args(argv)
    perception = dataclasses.replace(PerceptionParams(), model=args.model)
    rows = perceived_table(ClassicalMcaParams(), perception)
    print(f"{'input':14s} score  " + "  ".join(f"{c:>11s}" for c in CHANNELS)
          + "   (normalised RMS error / correlation)")
    for row in rows:
        cells = []
        for c in CHANNELS:
            r = row[f"{c}_r"]
            cells.append(f"{row[f'{c}_nrmse']:5.2f}/{'  -  ' if r is None else f'{r:5.2f}'}")
        print(f"{row['input']:14s} {row['score']:5.1f}  " + "  ".join(cells))
    total = sum(r["duration_s"] for r in rows)
    spent = sum(r["seconds"] for r in rows)
    print(f"MCA + judge: {total:.0f} s of motion in {spent:.2f} s ({total / spent:.0f}x real time)")


if __name__ == "__main__":
    main()
