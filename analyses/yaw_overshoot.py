"""The thesis's 3-5 deg yaw overshoot (section 3.3: "the target pose was not reached
precisely, the overshoot was in 3 degrees to 5 degrees range based on the initial
acceleration of the motion") from the identified seat loop.

The real seat's position loop feeds the target rate forward with a gain of ~1.78
(analyses/identify_drives.py), so on a ramp it runs ahead of its target by
(kff - 1) v / kpos and, while the rate target is still held after the position target
stops (the lab's yaw feeder holds it ~0.5 s), it keeps going to kff v / kpos past the
target. Here: JOINT_TARGETS ramps at 60 Hz (the lab's GUI) of speed v to a final angle, the
rate target held for h after the position target stops, through the twin's own seat axis
(sp7_drake.drives.identification.joint_response, the shipped parameters); one case of the
grid also through the whole controller twin (sp7_drake.replay.run.replay of the same
session) to show both agree. Minimum-jerk moves of the same peak speed (rate and position
ending together) for contrast.

Writes yaw_overshoot.csv and yaw_overshoot.png into --out.
Run: .venv/bin/python analyses/yaw_overshoot.py [--out outputs/yaw_overshoot] [--quick]
"""

from __future__ import annotations

import argparse
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sp7_drake.drives.identification import SEAT, joint_response, seat_inertia_kg_m2  # noqa: E402
from sp7_drake.drives.joint_drives import drive_arrays  # noqa: E402
from sp7_drake.drives.params import ActuatorParams  # noqa: E402
from sp7_drake.live.protocol import Q16  # noqa: E402
from sp7_drake.mechanism.geometry import Sp7Geometry  # noqa: E402
from sp7_drake.replay.log import ControllerLog  # noqa: E402


REPO = pathlib.Path(__file__).resolve().parents[1]
SPEEDS_DEG_S = (5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 45.0, 60.0, 90.0)
HOLDS_S = (0.0, 0.25, 0.5, 1.0)
TARGET_PERIOD_S = 1.0 / 60.0
ANGLE_DEG = 90.0
FRAME_S = 0.0125   # the real controller's MOTION_DATA period


def ramp_session(speed_deg_s: float, hold_s: float, angle_deg: float = ANGLE_DEG):
    """(frame times, position reference, rate reference) of a feeder ramp as the controller
    would log it at 80 Hz: targets every TARGET_PERIOD_S, Q16.16."""
    speed, angle = math.radians(speed_deg_s), math.radians(angle_deg)
    duration = angle / speed
    end = 1.0 + duration + hold_s + 2.5
    t = np.arange(0.0, end, FRAME_S)
    sent = np.floor((t - 1.0) / TARGET_PERIOD_S) * TARGET_PERIOD_S + 1.0
    q = np.clip((sent - 1.0) * speed, 0.0, angle)
    v = np.where((t >= 1.0) & (t < 1.0 + duration + hold_s), speed, 0.0)
    return t, np.trunc(q * Q16) / Q16, np.trunc(v * Q16) / Q16


def minimum_jerk_session(speed_deg_s: float, angle_deg: float = ANGLE_DEG):
    """The same angle as a minimum-jerk move with peak speed speed_deg_s."""
    angle = math.radians(angle_deg)
    duration = 1.875 * angle / math.radians(speed_deg_s)
    t = np.arange(0.0, 1.0 + duration + 2.5, FRAME_S)
    sent = np.floor((t - 1.0) / TARGET_PERIOD_S) * TARGET_PERIOD_S + 1.0
    s = np.clip((sent - 1.0) / duration, 0.0, 1.0)
    q = angle * (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5)
    v = angle / duration * (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4)
    return t, np.trunc(q * Q16) / Q16, np.trunc(v * Q16) / Q16


def overshoot_deg(t, q, final: float) -> float:
    return max(0.0, math.degrees(float(np.max(q) - final)))


def seat_axis(params: ActuatorParams, inertia: float, t, q_ref, v_ref) -> np.ndarray:
    change = np.ones(t.size, dtype=bool)
    change[1:] = (np.diff(q_ref) != 0) | (np.diff(v_ref) != 0)
    return joint_response(drive_arrays(params), SEAT, inertia, t[change], q_ref[change],
                          v_ref[change], t, 0.0)


def through_the_twin(t, q_ref, v_ref) -> np.ndarray:
    """The seat of the whole controller twin on the same JOINT_TARGETS session."""
    from sp7_drake.replay.run import replay
    from sp7_drake.twin.pipeline import load_pipeline_parts

    n = t.size
    joints = np.zeros((n, 7))
    joints[:, 6] = q_ref
    rates = np.zeros((n, 7))
    rates[:, 6] = v_ref
    echo = np.zeros((n, 6))
    echo_rates = np.zeros((n, 6))
    echo_rates[:, 0] = q_ref
    log = ControllerLog("<ramp session>", np.round(t * 1000.0), joints.copy(), np.zeros((n, 7)),
                        joints, rates, echo, echo_rates, None, np.arange(n) + 2)
    return replay(log, load_pipeline_parts(REPO / "diagrams" / "sp7_full.yaml"), "joint").q[:, 6]


def table(quick: bool = False) -> list[dict]:
    params = ActuatorParams()
    inertia = seat_inertia_kg_m2(Sp7Geometry(), params)
    rows = []
    speeds = SPEEDS_DEG_S[::3] if quick else SPEEDS_DEG_S
    for speed in speeds:
        for hold in HOLDS_S:
            t, q_ref, v_ref = ramp_session(speed, hold)
            q = seat_axis(params, inertia, t, q_ref, v_ref)
            rows.append({"profile": "ramp", "speed_deg_s": speed, "hold_s": hold,
                         "overshoot_deg": overshoot_deg(t, q, q_ref[-1])})
        t, q_ref, v_ref = minimum_jerk_session(speed)
        q = seat_axis(params, inertia, t, q_ref, v_ref)
        rows.append({"profile": "minimum_jerk", "speed_deg_s": speed, "hold_s": 0.0,
                     "overshoot_deg": overshoot_deg(t, q, q_ref[-1])})
    return rows


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=REPO / "outputs" / "yaw_overshoot")
    parser.add_argument("--quick", action="store_true", help="three speeds (a smoke run)")
    parser.add_argument("--twin-check", type=float, nargs=2, default=(20.0, 0.5),
                        metavar=("SPEED", "HOLD"),
                        help="the case also run through the whole controller twin")
    args = parser.parse_args(argv)
    rows = table(args.quick)
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "yaw_overshoot.csv", "w") as f:
        f.write("profile,speed_deg_s,hold_s,overshoot_deg\n")
        for r in rows:
            f.write(f"{r['profile']},{r['speed_deg_s']:g},{r['hold_s']:g},"
                    f"{r['overshoot_deg']:.4f}\n")
    speed, hold = args.twin_check
    t, q_ref, v_ref = ramp_session(speed, hold)
    params = ActuatorParams()
    model = seat_axis(params, seat_inertia_kg_m2(Sp7Geometry(), params), t, q_ref, v_ref)
    twin = through_the_twin(t, q_ref, v_ref)
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 4.5))
    for hold_s in HOLDS_S:
        points = [r for r in rows if r["profile"] == "ramp" and r["hold_s"] == hold_s]
        left.plot([r["speed_deg_s"] for r in points], [r["overshoot_deg"] for r in points],
                  "o-", label=f"ramp, rate held {hold_s:g} s")
    points = [r for r in rows if r["profile"] == "minimum_jerk"]
    left.plot([r["speed_deg_s"] for r in points], [r["overshoot_deg"] for r in points], "k^--",
              label="minimum-jerk move (peak speed)")
    left.axhspan(3.0, 5.0, color="tab:red", alpha=0.12, label="thesis: 3-5 deg")
    left.set_xlabel("commanded speed [deg/s]")
    left.set_ylabel(f"overshoot past the target [deg] ({ANGLE_DEG:g} deg move)")
    left.grid(alpha=0.3)
    left.legend(fontsize=8)
    right.step(t, np.degrees(q_ref), where="post", color="0.6", label="target")
    right.plot(t, np.degrees(model), label="seat axis model")
    right.plot(t, np.degrees(twin), "--", label="whole controller twin")
    right.set_xlim(1.0 + ANGLE_DEG / speed - 0.5, 1.0 + ANGLE_DEG / speed + hold + 1.5)
    right.set_ylim(ANGLE_DEG - 5, ANGLE_DEG + 1.5 * max(1.0, overshoot_deg(t, twin, q_ref[-1])))
    right.set_xlabel("t [s]")
    right.set_ylabel("seat yaw [deg]")
    right.set_title(f"{speed:g} deg/s, rate held {hold:g} s")
    right.grid(alpha=0.3)
    right.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out / "yaw_overshoot.png", dpi=90)
    plt.close(fig)
    print("overshoot past the target [deg] of a 90 deg JOINT_TARGETS ramp, rate held h s:")
    print("speed [deg/s] " + " ".join(f"h={h:<5g}" for h in HOLDS_S) + " minimum-jerk")
    for speed_row in sorted({r["speed_deg_s"] for r in rows}):
        cells = [r for r in rows if r["speed_deg_s"] == speed_row]
        print(f"{speed_row:13g} " + " ".join(f"{r['overshoot_deg']:7.2f}" for r in cells))
    check = {"speed_deg_s": speed, "hold_s": hold,
             "model_deg": overshoot_deg(t, model, q_ref[-1]),
             "twin_deg": overshoot_deg(t, twin, q_ref[-1]),
             "rms_difference_deg": math.degrees(float(np.sqrt(np.mean((model - twin) ** 2))))}
    print(f"check {speed:g} deg/s, held {hold:g} s: seat axis model {check['model_deg']:.3f} "
          f"deg, whole twin {check['twin_deg']:.3f} deg, RMS difference "
          f"{check['rms_difference_deg']:.4f} deg")
    print(f"wrote {args.out}/yaw_overshoot.csv, yaw_overshoot.png")
    return {"table": rows, "twin_check": check}


if __name__ == "__main__":
    main()
