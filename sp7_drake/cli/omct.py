"""`sp7 omct`: the Objective Motion Cueing Test of the MCA (sp7_drake.perception.omct)."""

from __future__ import annotations

import argparse
import math
import pathlib

from sp7_drake.cli.errors import ArgumentError
from sp7_drake.cli.kinematics import add_geometry_option, geometry_of
from sp7_drake.cli.mca import add_cueing_options, add_force_option, check_output_folder


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "omct", help="the Objective Motion Cueing Test of the MCA (gain and phase, Sinacori)",
        description="Run the OMCT's ten tests at its twelve frequencies (0.1 .. 15.85 rad/s) "
                    "through the MCA: gain and phase of the fundamental, beside the linear "
                    "prediction from the parameters; the Sinacori fidelity point at 1 rad/s of "
                    "every direct channel.",
        epilog="writes omct.csv (test,input,output,frequency_rad_s,gain,phase_deg,...), "
               "omct.png, sinacori.csv, sinacori.png into --out. The amplitudes default to "
               "small values that keep the MCA linear (the standard's table is not shipped): "
               "--angle-deg and --specific-force set others.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--params", type=pathlib.Path, metavar="FILE", help="MCA parameter YAML")
    add_geometry_option(p)
    p.add_argument("--angle-deg", type=float, metavar="DEG",
                   help="amplitude of the rotation tests' input angle [deg] (default 0.05)")
    p.add_argument("--specific-force", dest="specific_force", type=float, metavar="M_S2",
                   help="amplitude of the translation tests' input specific force [m/s^2] "
                        "(default 0.01)")
    p.add_argument("--head", type=float, metavar="M", default=0.75,
                   help="the head above the seat [m] (default 0.75)")
    p.add_argument("--frequencies", metavar="W,W,...",
                   help="the OMCT frequencies to run [rad/s], a comma list of the twelve "
                        "(0.1, 0.158, 0.251, 0.398, 0.631, 1, 1.585, ..., 15.85) that includes "
                        "1 (the Sinacori points); default all twelve")
    add_cueing_options(p)
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR",
                   help="folder for omct.csv, omct.png, sinacori.csv and sinacori.png")
    add_force_option(p)


def _cueing(args, geometry):
    """The Cueing of --cueing with the head placed at --head above the seat."""
    import dataclasses

    from sp7_drake.cli.mca import load_cueing
    from sp7_drake.perception.params import HeadPlacement, PerceptionParams

    perception = dataclasses.replace(PerceptionParams(),
                                     head=HeadPlacement(height_above_seat_m=args.head))
    return load_cueing(args, perception, geometry)


def frequencies_of(text: str | None) -> tuple[float, ...]:
    """The OMCT frequencies [rad/s] of --frequencies: each within 1 % of one of the twelve
    (snapped to it), 1 rad/s among them; None: all twelve."""
    from sp7_drake.perception.omct import FREQUENCIES_RAD_S

    if text is None:
        return FREQUENCIES_RAD_S
    chosen = set()
    for cell in text.split(","):
        try:
            w = float(cell)
        except ValueError:
            raise ArgumentError(f"--frequencies: {cell.strip()!r} is not a number") from None
        match = [f for f in FREQUENCIES_RAD_S if math.isfinite(w) and abs(w - f) <= 0.01 * f]
        if not match:
            raise ArgumentError(f"--frequencies: {cell.strip()} rad/s is not an OMCT frequency "
                                "(" + ", ".join(f"{f:.3g}" for f in FREQUENCIES_RAD_S) + ")")
        chosen.add(match[0])
    if 1.0 not in chosen:
        raise ArgumentError("--frequencies must include 1 (rad/s): the Sinacori points are "
                            "taken there")
    return tuple(sorted(chosen))


def run(args) -> int:
    from sp7_drake.mca.loading import load_mca_params
    from sp7_drake.mca.params import ClassicalMcaParams
    from sp7_drake.outputs import staged_output
    from sp7_drake.perception.omct import DEFAULT_AMPLITUDES, run_omct
    from sp7_drake.perception.omct_report import write_omct_report

    check_output_folder(args.out, "omct", args.force)
    frequencies = frequencies_of(args.frequencies)
    amplitudes = dict(DEFAULT_AMPLITUDES)
    if args.angle_deg is not None:
        if not (math.isfinite(args.angle_deg) and 0.0 < args.angle_deg <= 30.0):
            raise ArgumentError(f"--angle-deg must lie in (0, 30] deg, got {args.angle_deg}")
        amplitudes["angle_rad"] = math.radians(args.angle_deg)
    if args.specific_force is not None:
        if not (math.isfinite(args.specific_force) and 0.0 < args.specific_force <= 40.0):
            raise ArgumentError(f"--specific-force must lie in (0, 40] m/s^2, got "
                                f"{args.specific_force}")
        amplitudes["force_m_s2"] = args.specific_force
    if not (math.isfinite(args.head) and 0.0 <= args.head <= 2.0):
        raise ArgumentError(f"--head must lie in [0, 2] m, got {args.head}")
    params = load_mca_params(args.params) if args.params is not None else ClassicalMcaParams()
    geometry = geometry_of(args.geometry)
    cueing = _cueing(args, geometry)
    from sp7_drake.perception.omct import PERIODS, SETTLE_S
    from sp7_drake.quick import QUICK_PERIODS, quick, say

    settle_s, periods = (0.0, QUICK_PERIODS) if quick() else (SETTLE_S, PERIODS)
    if quick():
        say(f"the OMCT settles {QUICK_PERIODS} period(s) instead of {SETTLE_S:g} s and fits "
            f"{QUICK_PERIODS} instead of {PERIODS}")
    rows = run_omct(params, geometry.seat_height_m + args.head, amplitudes, cueing=cueing,
                    frequencies=frequencies, settle_s=settle_s, periods=periods)
    title = f"OMCT: {args.params or 'shipped MCA'}" + ("" if cueing is None else
                                                        f", {args.cueing}")
    with staged_output(args.out, "omct") as stage:
        points = write_omct_report(stage, rows, title)
    if cueing is None:
        nonlinear = sum(not r["linear"] for r in rows)
        print(f"OMCT: {len(rows)} points, {nonlinear} outside the linear prediction (1 %, 1 deg)")
    else:
        print(f"OMCT of {args.cueing}: {len(rows)} points (describing function)")
    print("Sinacori at 1 rad/s: " + ", ".join(
        f"{p['channel']} {p['gain']:.2f} / {p['phase_distortion_deg']:.0f} deg" for p in points))
    print(f"wrote {args.out}/omct.csv, omct.png, sinacori.csv, sinacori.png")
    return 0
