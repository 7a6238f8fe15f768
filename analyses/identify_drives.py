"""The seat drive identified from the real SP7 controller's log: the figures behind the seat's
servo law in params/sp7_actuators.yaml.

The 126 s yaw session (data/sp7_controller_logs/SP7MotionData-20220601183017.log: the seat
by JOINT_TARGETS from 0 to 300 deg at 5 deg/s) against the twin's own seat axis
(sp7_drake.drives.identification: the drive law, the twin's command chain, the seat's
inertia from the plant). It measures:

- the unit of the logged seat rate qdot7 (x rad/s);
- the servo law (position loop with velocity feed-forward -> velocity loop): feed-forward
  and position gain by least squares for each transport delay of a grid, their 95 %
  intervals, the delay profile;
- what the data cannot identify: the velocity loop's gain (profile), its integral gain
  (fitted with the rest: its interval), the cranks (never moved: their references);
- the former law (a PID without feed-forward) at its best fit, for comparison;
- the shipped parameters' residual (the YAML must agree with this fit).

Writes identification.json and identification.png into --out.
Run: .venv/bin/python analyses/identify_drives.py [--out outputs/identify_drives] [--quick]
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sp7_drake.drives.identification import (SEAT, fit_drive, joint_response,  # noqa: E402
                                             profile, rate_unit_scale, reference_events,
                                             seat_inertia_kg_m2, with_drive)
from sp7_drake.drives.joint_drives import drive_arrays  # noqa: E402
from sp7_drake.drives.params import ActuatorParams  # noqa: E402
from sp7_drake.mechanism.geometry import Sp7Geometry  # noqa: E402
from sp7_drake.outputs import json_safe  # noqa: E402
from sp7_drake.replay.log import read_controller_log  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[1]
SESSION = REPO / "data" / "sp7_controller_logs" / "SP7MotionData-20220601183017.log"
SERVO = ("velocity_feedforward", "position_gain_1_s")
DELAYS_S = (0.0, 0.002, 0.004, 0.006, 0.008, 0.010, 0.012)
VELOCITY_LOOP_RAD_S = (15.0, 25.0, 50.0, 100.0, 200.0)


def identify(path=SESSION, quick: bool = False) -> dict:
    """Every figure of the module docstring, as a dict (quick: fewer grid points)."""
    log = read_controller_log(path)
    t, q, qref, qdotref = log.t, log.q[:, SEAT], log.qref[:, SEAT], log.qdotref[:, SEAT]
    params = ActuatorParams()
    inertia = seat_inertia_kg_m2(Sp7Geometry(), params)
    events = reference_events(t, qref, qdotref)
    data = (SEAT, inertia, *events, t, q)
    moving = qdotref != 0.0
    steady = moving & (t > t[np.argmax(moving)] + 3.0) & (t < t[len(t) - 1 - np.argmax(moving[::-1])] - 1.0)
    scale, scale_error, scale_frames = rate_unit_scale(t, q, log.qdot[:, SEAT], steady)

    delays = DELAYS_S[:2] if quick else DELAYS_S
    servo = fit_drive(params, "seat", SERVO, (1.7, 8.0), *data, delays)
    fitted = with_drive(params, "seat", delay_s=servo.delay_s, **dict(zip(SERVO, servo.values)))
    loops = VELOCITY_LOOP_RAD_S[2:4] if quick else VELOCITY_LOOP_RAD_S
    loop_profile = profile(fitted, "seat", "velocity_gain_nm_s_rad",
                           [inertia * w for w in loops], SERVO, servo.values, *data,
                           servo.delay_s)
    out = {
        "log": str(pathlib.Path(path).name), "frames": log.frames,
        "seat_inertia_kg_m2": inertia,
        "seat_rate_unit": {"scale": scale, "standard_error": scale_error,
                           "frames": scale_frames,
                           "meaning": "qdot7 = scale x dq7/dt [rad/s], over the steady ramp"},
        "servo_fit": servo.as_dict(),
        "velocity_loop_profile": [{"bandwidth_rad_s": w, "velocity_gain_nm_s_rad": g,
                                   "rms_deg": math.degrees(r)}
                                  for w, (g, r) in zip(loops, loop_profile)],
        "cranks": {"reference_values_rad": sorted(set(np.unique(log.qref[:, :6]).tolist())),
                   "measured_range_deg": float(np.degrees(np.ptp(log.q[:, :6], axis=0)).max()),
                   "identifiable": False},
    }
    if not quick:
        integral = fit_drive(fitted, "seat", SERVO + ("velocity_integral_gain_nm_rad",),
                             (*servo.values, 100.0), *data, [servo.delay_s],
                             bounds=([0.0, 0.1, 0.0], [5.0, 100.0, 1e5]))
        out["velocity_integral_fit"] = integral.as_dict()
        pid = fit_drive(with_drive(params, "seat", law="pid"), "seat", ("kp", "ki", "kd"),
                        (1500.0, 300.0, 42.0), *data, [0.0],
                        bounds=([1.0, 0.0, 0.0], [1e5, 1e5, 400.0]))
        out["pid_fit"] = pid.as_dict()
    shipped = joint_response(drive_arrays(params), SEAT, inertia, *events, t, q[0]) - q
    out["shipped_seat"] = {"rms_deg": math.degrees(float(np.sqrt(np.mean(shipped ** 2)))),
                           "max_deg": math.degrees(float(np.abs(shipped).max())),
                           "parameters": {n: getattr(params.seat, n)
                                          for n in SERVO + ("delay_s",)}}
    fit = joint_response(drive_arrays(fitted), SEAT, inertia, *events, t, q[0])
    out["_series"] = {"t": t, "real": q, "reference": qref, "fit": fit}
    return out


def figure(result: dict) -> plt.Figure:
    s = result["_series"]
    t, real, ref, fit = s["t"], np.degrees(s["real"]), np.degrees(s["reference"]), \
        np.degrees(s["fit"])
    moving = np.flatnonzero(np.diff(ref) != 0.0)
    start, stop = t[moving[0] + 1], t[moving[-1] + 1]
    fig, axes = plt.subplots(2, 3, figsize=(15, 7))
    for c, (label, lo, hi) in enumerate((("ramp start", start - 0.3, start + 1.2),
                                         ("stop", stop - 0.3, stop + 1.5))):
        inside = (t >= lo) & (t <= hi)
        top, bottom = axes[0, c], axes[1, c]
        top.step(t[inside], ref[inside], where="post", color="0.6", label="reference")
        top.plot(t[inside], real[inside], label="real SP7")
        top.plot(t[inside], fit[inside], "--", label="identified servo law")
        bottom.plot(t[inside], fit[inside] - real[inside], color="tab:red")
        top.set_title(f"seat yaw, {label}")
        top.set_ylabel("angle [deg]")
        bottom.set_ylabel("model - real [deg]")
        bottom.set_xlabel("t [s]")
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
        top.legend(fontsize=8)
    delay = result["servo_fit"]["delay_profile"]
    axes[0, 2].plot([1e3 * d["delay_s"] for d in delay], [d["rms_deg"] for d in delay], "o-")
    axes[0, 2].set_xlabel("transport delay [ms]")
    axes[0, 2].set_ylabel("best RMS [deg]")
    axes[0, 2].set_title("delay profile (flat: not identified)")
    loop = result["velocity_loop_profile"]
    axes[1, 2].semilogx([p["bandwidth_rad_s"] for p in loop], [p["rms_deg"] for p in loop], "o-")
    axes[1, 2].set_xlabel("velocity loop bandwidth kv / J [rad/s]")
    axes[1, 2].set_ylabel("best RMS [deg]")
    axes[1, 2].set_title("velocity loop profile")
    for ax in axes[:, 2]:
        ax.grid(alpha=0.3)
    fit = result["servo_fit"]
    fig.suptitle(f"{result['log']}: feed-forward {fit['parameters']['velocity_feedforward']:.3f}, "
                 f"position gain {fit['parameters']['position_gain_1_s']:.2f} /s, delay "
                 f"{1e3 * fit['delay_s']:.0f} ms: RMS {fit['rms_deg']:.4f} deg")
    fig.tight_layout()
    return fig


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--log", type=pathlib.Path, default=SESSION)
    parser.add_argument("--out", type=pathlib.Path, default=REPO / "outputs" / "identify_drives")
    parser.add_argument("--quick", action="store_true",
                        help="two delays and two velocity-loop gains only (a smoke run)")
    args = parser.parse_args(argv)
    result = identify(args.log, args.quick)
    args.out.mkdir(parents=True, exist_ok=True)
    fig = figure(result)
    fig.savefig(args.out / "identification.png", dpi=90)
    plt.close(fig)
    report = {k: v for k, v in result.items() if not k.startswith("_")}
    (args.out / "identification.json").write_text(json.dumps(json_safe(report), indent=2) + "\n")
    servo = result["servo_fit"]
    unit = result["seat_rate_unit"]
    print(f"seat rate unit: qdot7 = {unit['scale']:.1f} (+-{unit['standard_error']:.1f}) x rad/s")
    print("servo law: " + ", ".join(f"{n} {v:.4g} (95 % {lo:.4g}..{hi:.4g})"
                                    for (n, v), (lo, hi) in zip(servo["parameters"].items(),
                                                                servo["ci95"].values()))
          + f", delay {1e3 * servo['delay_s']:.0f} ms: RMS {servo['rms_deg']:.4f} deg, max "
            f"{servo['max_deg']:.3f} deg")
    print("delay profile: " + ", ".join(f"{1e3 * d['delay_s']:.0f} ms {d['rms_deg']:.4f}"
                                        for d in servo["delay_profile"]))
    print("velocity loop profile: " + ", ".join(
        f"{p['bandwidth_rad_s']:g} rad/s {p['rms_deg']:.4f}" for p in result["velocity_loop_profile"]))
    if "velocity_integral_fit" in result:
        ci = result["velocity_integral_fit"]["ci95"]["velocity_integral_gain_nm_rad"]
        print(f"velocity-loop integral gain: 95 % {ci[0]:.3g}..{ci[1]:.3g} N m/rad, RMS "
              f"{result['velocity_integral_fit']['rms_deg']:.4f} deg")
        pid = result["pid_fit"]
        print(f"best PID without feed-forward: RMS {pid['rms_deg']:.3f} deg "
              f"(kp {pid['parameters']['kp']:.4g}, ki {pid['parameters']['ki']:.4g}, kd "
              f"{pid['parameters']['kd']:.4g})")
    shipped = result["shipped_seat"]
    print(f"shipped seat parameters: RMS {shipped['rms_deg']:.4f} deg; cranks: references "
          f"{result['cranks']['reference_values_rad']} rad, never moved (not identifiable)")
    print(f"wrote {args.out}/identification.json, identification.png")
    return result


if __name__ == "__main__":
    main()
