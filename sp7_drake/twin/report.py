"""The files of `sp7 simulate`: reference.csv, platform.csv, joints.csv, sensors.csv,
summary.json and the figures tracking.png, joints.png, sensors.png."""

from __future__ import annotations

import json
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sp7_drake.figure_layout import fixed_layout  # noqa: E402
from sp7_drake.mca.params import ClassicalMcaParams  # noqa: E402
from sp7_drake.mca.report import REFERENCE_COLUMNS  # noqa: E402
from sp7_drake.outputs import write_csv  # noqa: E402
from sp7_drake.mca.summary import (  # noqa: E402
    POSE_AXES, peaks_summary, reference_verdicts)
from sp7_drake.mechanism.joint_io import POSE_COLUMNS  # noqa: E402
from sp7_drake.drives.params import ActuatorParams  # noqa: E402
from sp7_drake.drives.joint_drives import drive_arrays  # noqa: E402
from sp7_drake.twin.peaks import named_peaks  # noqa: E402
from sp7_drake.twin.poses import tracking_errors  # noqa: E402
from sp7_drake.twin.simulate import TwinRun  # noqa: E402

JOINTS = tuple(f"crank_{i}" for i in range(6)) + ("seat_yaw",)
JOINT_COLUMNS = (("t",) + tuple(f"{j}_target" for j in JOINTS) + tuple(f"{j}_target_rate" for j in JOINTS)
                 + tuple(f"{j}" for j in JOINTS) + tuple(f"{j}_rate" for j in JOINTS)
                 + tuple(f"{j}_torque" for j in JOINTS))


SENSOR_COLUMNS = (("t",) + tuple(f"tracker_{c}" for c in ("x", "y", "z", "qw", "qx", "qy", "qz"))
                  + ("tracker_tracking",)
                  + tuple(f"hmd_{c}" for c in ("x", "y", "z", "qw", "qx", "qy", "qz"))
                  + ("hmd_tracking", "view_error_tracker_m", "view_error_tracker_rad",
                     "view_error_fk_m", "view_error_fk_rad"))


def _settled(flag: np.ndarray) -> np.ndarray:
    # The compensation reads the devices one update late: a sample counts once the device
    # has been tracking for the two log samples before it as well.
    ok = flag > 0.5
    return ok & np.r_[False, ok[:-1]] & np.r_[False, False, ok[:-2]]


def view_error_valid(run: TwinRun) -> tuple[np.ndarray, np.ndarray]:
    """Masks (K,) of the samples where compensation (a) and (b) had fresh device data."""
    return (_settled(run.tracker_tracking) & _settled(run.hmd_tracking),
            _settled(run.hmd_tracking))


def view_error_summary(run: TwinRun) -> dict:
    """RMS and max of the HMD-in-platform error of compensation (a) by the Vive tracker and
    (b) by forward kinematics, over the samples where the devices it uses were tracking."""
    out = {}

    valid_a, valid_b = view_error_valid(run)
    for name, cols, valid in (("tracker", (0, 1), valid_a), ("fk", (2, 3), valid_b)):
        position, angle = run.view_error[valid, cols[0]], run.view_error[valid, cols[1]]
        if position.size == 0:
            out[name] = None
            continue
        out[name] = {"position_rms_mm": 1e3 * float(np.sqrt(np.mean(position ** 2))),
                     "position_max_mm": 1e3 * float(position.max()),
                     "orientation_rms_deg": math.degrees(float(np.sqrt(np.mean(angle ** 2)))),
                     "orientation_max_deg": math.degrees(float(angle.max())),
                     "samples": int(position.size)}
    return out


def twin_summary(params: ClassicalMcaParams, actuators: ActuatorParams, run: TwinRun) -> dict:
    """summary.json's figures."""
    position, angle = tracking_errors(run.platform_reference[:, 0:6], run.platform_pose)
    arrays = drive_arrays(actuators)
    peaks = named_peaks(run.peaks, params)
    torque_peak, speed_peak, true_use = peaks["torque"], peaks["speed"], peaks["true_use"]
    out = {
        "duration_s": run.simulated_s,
        "samples": int(len(run.t)),
        "realtime_factor": run.realtime_factor,
        "simulation_wall_time_s": run.wall_time_s,
        "build_time_s": run.build_time_s,
        "tracking_error": {
            "position_rms_mm": 1e3 * float(np.sqrt(np.mean(position ** 2))),
            "position_max_mm": 1e3 * float(position.max()),
            "orientation_rms_deg": math.degrees(float(np.sqrt(np.mean(angle ** 2)))),
            "orientation_max_deg": math.degrees(float(angle.max())),
        },
        "peak_true_workspace_use_percent": {a: float(true_use[j])
                                            for j, a in enumerate(POSE_AXES)},
        "joint_torque_peak_nm": dict(zip(JOINTS, torque_peak.tolist())),
        "joint_torque_limit_nm": dict(zip(JOINTS, arrays.torque_limit.tolist())),
        "joint_speed_peak_rad_s": dict(zip(JOINTS, speed_peak.tolist())),
        "joint_speed_limit_rad_s": dict(zip(JOINTS, arrays.speed_limit.tolist())),
        "unreachable_references": int(np.count_nonzero(run.reachability)),
        "view_error": view_error_summary(run),
        "tracking_loss_percent": {
            "tracker": 100.0 * float(1.0 - run.tracker_tracking.mean()),
            "hmd": 100.0 * float(1.0 - run.hmd_tracking.mean())},
    }
    reference = peaks_summary(params, peaks["reference_use"], peaks["tilt_rate"],
                              peaks["tilt_acceleration"])
    out.update({f"reference_{k}" if k == "peak_workspace_use_percent" else k: v
                for k, v in reference.items()})
    out["verdicts"] = verdicts(params, reference, true_use, torque_peak, speed_peak,
                               arrays.torque_limit, arrays.speed_limit)
    out["limits_respected"] = all(out["verdicts"].values())
    return out


def verdicts(params: ClassicalMcaParams, reference: dict, true_use: np.ndarray,
             torque_peak: np.ndarray, speed_peak: np.ndarray, torque_limit: np.ndarray,
             speed_limit: np.ndarray) -> dict[str, bool]:
    """Each limit a run must keep, judged from what it is about: the plant's true pose
    against the prescribed box (peak use (6) <= 100 %), the reference's tilt rate and
    acceleration against their thresholds, and every drive below its torque and speed limits
    (peaks (7); a drive at its limit could not do what it was asked)."""
    return {
        "true_pose_inside_workspace": bool(np.all(true_use <= 100.0 + 1e-9)),
        **reference_verdicts(reference),
        "drive_torques_below_limits": bool(np.all(torque_peak < torque_limit)),
        "drive_speeds_below_limits": bool(np.all(speed_peak < speed_limit)),
    }


def tracking_figure(run: TwinRun, title: str) -> plt.Figure:
    """Reference against the plant's true pose per axis, and the tracking error."""
    scale = (1e3, 1e3, 1e3, math.degrees(1), math.degrees(1), math.degrees(1))
    labels = ("x [mm]", "y [mm]", "z [mm]", "roll [deg]", "pitch [deg]", "yaw [deg]")
    fig, axes = plt.subplots(7, 1, figsize=(11, 14), sharex=True)
    for j in range(6):
        axes[j].plot(run.t, run.platform_reference[:, j] * scale[j], color="0.5", lw=1.6,
                     label="reference (MCA)")
        axes[j].plot(run.t, run.platform_pose[:, j] * scale[j], color="tab:blue", lw=1.0,
                     ls="--", label="plant (true)")
        axes[j].set_ylabel(labels[j])
        axes[j].grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    position, angle = tracking_errors(run.platform_reference[:, 0:6], run.platform_pose)
    axes[6].plot(run.t, position * 1e3, color="tab:red", lw=1.0, label="position [mm]")
    right = axes[6].twinx()
    right.plot(run.t, np.degrees(angle), color="tab:purple", lw=1.0, label="orientation [deg]")
    axes[6].set_ylabel("error [mm]", color="tab:red")
    right.set_ylabel("error [deg]", color="tab:purple")
    axes[6].set_xlabel("t [s]")
    fig.suptitle(title)
    fixed_layout(fig, right=0.85, top=0.45, hspace=0.25)
    return fig


def joints_figure(actuators: ActuatorParams, run: TwinRun, title: str) -> plt.Figure:
    """Joint torques and speeds against their limits."""
    arrays = drive_arrays(actuators)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(11, 7), sharex=True)
    for j, name in enumerate(JOINTS):
        top.plot(run.t, run.actuation[:, j], lw=0.9, label=name)
        bottom.plot(run.t, run.joint_state[:, 7 + j], lw=0.9, label=name)
    for ax, limit, unit in ((top, arrays.torque_limit, "torque [N m]"),
                            (bottom, arrays.speed_limit, "speed [rad/s]")):
        for value in sorted(set(limit.tolist())):
            ax.axhline(value, color="tab:red", ls="--", lw=0.8)
            ax.axhline(-value, color="tab:red", ls="--", lw=0.8)
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
    top.legend(ncol=7, fontsize=8, loc="upper right")
    bottom.set_xlabel("t [s]")
    fig.suptitle(title + " (red: limits)")
    fixed_layout(fig, top=0.45, hspace=0.15)
    return fig


def _shade_losses(ax, t: np.ndarray, tracking: np.ndarray, colour: str, label: str) -> None:
    """Shade the spans where a device held its last sample (loss of tracking)."""
    lost = tracking < 0.5
    edges = np.flatnonzero(np.diff(np.r_[0, lost.astype(int), 0]))
    for n, (a, b) in enumerate(zip(edges[0::2], edges[1::2])):
        ax.axvspan(t[a], t[min(b, len(t) - 1)], color=colour, alpha=0.25, lw=0,
                   label=label if n == 0 else None)


def sensors_figure(run: TwinRun, title: str) -> plt.Figure:
    """The sensor stage: the view error of motion compensation (a) by the Vive tracker and
    (b) by forward kinematics of the measured joints, with the devices' losses of tracking."""
    fig, (top, middle, bottom) = plt.subplots(3, 1, figsize=(11, 8), sharex=True)
    valid_a, valid_b = view_error_valid(run)
    for ax, col, scale, unit in ((top, 0, 1e3, "view position error [mm]"),
                                 (middle, 1, math.degrees(1), "view orientation error [deg]")):
        # Samples without fresh device data are left as gaps (NaN).
        ax.plot(run.t, np.where(valid_a, run.view_error[:, col] * scale, np.nan),
                color="tab:orange", lw=0.8, label="(a) by the Vive tracker")
        ax.plot(run.t, np.where(valid_b, run.view_error[:, col + 2] * scale, np.nan),
                color="tab:blue", lw=0.8, label="(b) by FK of the crank angles")
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
    top.legend(loc="upper right", fontsize=8)
    bottom.step(run.t, run.tracker_tracking + 2.0, where="post", color="tab:orange", lw=0.8,
                label="tracker")
    bottom.step(run.t, run.hmd_tracking, where="post", color="tab:green", lw=0.8, label="HMD")
    _shade_losses(bottom, run.t, run.tracker_tracking, "tab:orange", "tracker lost")
    _shade_losses(bottom, run.t, run.hmd_tracking, "tab:green", "HMD lost")
    bottom.legend(loc="center right", fontsize=8)
    bottom.set_yticks([0, 1, 2, 3], ["HMD lost", "HMD ok", "tracker lost", "tracker ok"])
    bottom.set_ylim(-0.3, 3.3)
    bottom.set_xlabel("t [s]")
    bottom.grid(alpha=0.3)
    loss = 100.0 * (1.0 - run.tracker_tracking.mean()), 100.0 * (1.0 - run.hmd_tracking.mean())
    bottom.set_title(f"loss of tracking: tracker {loss[0]:.2f} %, HMD {loss[1]:.2f} %",
                     fontsize=9)
    fig.suptitle(title + ": motion compensation (HMD pose in the platform frame)")
    fixed_layout(fig, left=1.1, top=0.45, hspace=0.2)
    return fig


def write_twin_report(folder: pathlib.Path, params: ClassicalMcaParams,
                      actuators: ActuatorParams, run: TwinRun, source: str, extra: dict,
                      seat_height_m: float, perception=None) -> dict:
    """Write every file of the run into folder, the cueing judge's on the plant's true pose
    (perception: PerceptionParams, default the built-in ones); return the summary."""
    from sp7_drake.perception.params import PerceptionParams
    from sp7_drake.perception.report import write_perception

    write_csv(folder / "reference.csv",
                     np.column_stack([run.t, run.platform_reference, run.tilt]), REFERENCE_COLUMNS)
    write_csv(folder / "platform.csv", np.column_stack([run.t, run.platform_pose]),
                     POSE_COLUMNS)
    write_csv(folder / "sensors.csv",
                     np.column_stack([run.t, run.tracker_pose, run.tracker_tracking, run.hmd_pose,
                                      run.hmd_tracking, run.view_error]), SENSOR_COLUMNS)
    write_csv(folder / "joints.csv",
                     np.column_stack([run.t, run.joint_command, run.joint_state, run.actuation]),
                     JOINT_COLUMNS)
    summary = {"source": source, **twin_summary(params, actuators, run), **extra}
    summary["perception"] = write_perception(
        folder, perception or PerceptionParams(), run.t, run.vehicle_motion, run.platform_pose,
        seat_height_m, f"SP7 twin: {source}")
    (folder / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n")
    title = f"SP7 twin: {source}"
    for name, fig in (("tracking.png", tracking_figure(run, title)),
                      ("joints.png", joints_figure(actuators, run, title)),
                      ("sensors.png", sensors_figure(run, title))):
        fig.savefig(folder / name, dpi=110)
        plt.close(fig)
    return summary
