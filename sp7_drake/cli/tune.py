"""`sp7 tune`: the abstraction layer's 18 values -> a full MCA parameter file, and back."""

from __future__ import annotations

import argparse
import math
import pathlib

from sp7_drake.cli.errors import ArgumentError

EPILOG = """\
examples:
  sp7 tune params/abstraction.yaml --out my_mca.yaml      values -> MCA parameters
  sp7 tune --preset car --responsiveness 70 --out car.yaml
  sp7 tune --from my_mca.yaml                             parameters -> nearest values
  sp7 tune params/abstraction.yaml --cueing mpc --out my_mpc.yaml   values -> MPC weights
  sp7 mca --scenario braking --params my_mca.yaml --out run

The two sliders act on the values as the SP7 lab's tuning GUI did on its min/max sets:
--responsiveness R moves every intensity by R - 50, --smoothness S every smoothness by S - 50
and every truthfulness by (50 - S) / 2 (each kept in [0, 100]); 50 leaves them as given.
Presets (sp7_drake/data/presets): """


def add_parser(subparsers) -> None:
    from sp7_drake.tuning.presets import PRESETS

    p = subparsers.add_parser(
        "tune", help="the tuning abstraction layer: 18 values 0-100 <-> MCA parameters",
        description="Per axis (surge, sway, heave, roll, pitch, yaw) intensity, smoothness "
                    "and truthfulness, 0-100, mapped to the MCA parameters they stand for "
                    "(sp7_drake/tuning/maps.py says which and why; 50 everywhere is the "
                    "shipped set).",
        epilog=EPILOG + ", ".join(f"{k} ({v})" for k, v in PRESETS.items()),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("abstraction", nargs="?", type=pathlib.Path, metavar="ABSTRACT.yaml",
                        help="the 18 values (axes left out stay at 50)")
    source.add_argument("--preset", choices=sorted(PRESETS), help="a shipped set of values")
    source.add_argument("--from", dest="from_params", type=pathlib.Path, metavar="PARAMS.yaml",
                        help="print the values nearest to an MCA parameter file")
    p.add_argument("--responsiveness", type=float, default=50.0, metavar="R",
                   help="0-100, the lab's responsiveness slider (default 50: as given)")
    p.add_argument("--smoothness", type=float, default=50.0, metavar="S",
                   help="0-100, the lab's smoothness slider (default 50: as given)")
    p.add_argument("--cueing", choices=("classical", "mpc"), default="classical",
                   help="whose parameters the values stand for: the classical MCA's "
                        "(default) or the model-predictive cueing's weights "
                        "(sp7_drake/mpc/tuning.py; a file for --mpc-params)")
    p.add_argument("--base", type=pathlib.Path, metavar="PARAMS.yaml",
                   help="parameters for the fields the layer does not move, the MCA's or "
                        "with --cueing mpc the MPC's (default: the shipped ones)")
    p.add_argument("--force", action="store_true",
                   help="replace --out when the file exists (never one of the inputs)")
    p.add_argument("--out", type=pathlib.Path, metavar="FILE",
                   help="the MCA parameter file to write (with --from: the values' YAML)")


def run(args) -> int:
    from sp7_drake.cli.simulate import check_file_destination
    from sp7_drake.outputs import staged_file
    from sp7_drake.tuning.params_yaml import params_yaml

    for name in ("responsiveness", "smoothness"):
        value = getattr(args, name)
        if not (math.isfinite(value) and 0.0 <= value <= 100.0):
            raise ArgumentError(f"--{name} must lie in [0, 100], got {value}")
    if args.out is not None:
        check_file_destination(args.out, "--out", (args.abstraction, args.from_params,
                                                   args.base), args.force)
    if args.from_params is not None:
        if args.cueing != "classical":
            raise ArgumentError("--from reads classical MCA parameters; with --cueing mpc give "
                                "the values (ABSTRACT.yaml or --preset)")
        return _show_nearest(args)
    if args.out is None:
        raise ArgumentError("--out FILE is needed: where to write the parameters")
    abstraction, origin = _abstraction_of(args)
    if args.cueing == "mpc":
        from sp7_drake.mpc.params import load_mpc_params
        from sp7_drake.mpc.tuning import abstraction_to_mpc, mpc_params_yaml

        base = load_mpc_params(args.base) if args.base is not None else None
        text = mpc_params_yaml(abstraction_to_mpc(abstraction, base), abstraction, origin)
    else:
        text = params_yaml(_params_of(abstraction, args.base), abstraction, origin)
    with staged_file(args.out) as stage:
        stage.write_text(text)
    print(f"wrote {args.out}: {'MPC' if args.cueing == 'mpc' else 'MCA'} parameters of "
          f"{origin}")
    return 0


def _abstraction_of(args):
    from sp7_drake.tuning.abstraction import load_abstraction
    from sp7_drake.tuning.presets import load_preset
    from sp7_drake.tuning.presets import apply_sliders

    if args.preset is not None:
        abstraction, origin = load_preset(args.preset), f"preset {args.preset}"
    else:
        abstraction, origin = load_abstraction(args.abstraction), str(args.abstraction)
    if (args.responsiveness, args.smoothness) != (50.0, 50.0):
        abstraction = apply_sliders(abstraction, args.responsiveness, args.smoothness)
        origin += f", responsiveness {args.responsiveness:g}, smoothness {args.smoothness:g}"
    return abstraction, origin


def _params_of(abstraction, base_path):
    from sp7_drake.config import ParameterError
    from sp7_drake.mca.loading import load_mca_params
    from sp7_drake.mca.validate import problems_of
    from sp7_drake.tuning.maps import abstraction_to_params

    base = load_mca_params(base_path) if base_path is not None else None
    params = abstraction_to_params(abstraction, base)
    problems = problems_of(params)
    if problems:  # only a --base can cause this: the cube itself is valid everywhere
        raise ParameterError(f"{base_path} with the abstraction values", problems)
    return params


def _show_nearest(args) -> int:
    from sp7_drake.outputs import staged_file
    from sp7_drake.tuning.abstraction import abstraction_yaml
    from sp7_drake.mca.loading import load_mca_params
    from sp7_drake.tuning.maps import nearest_abstraction

    nearest = nearest_abstraction(load_mca_params(args.from_params))
    worst = max(nearest.worst_deviation_percent.values())
    off = {k: v for k, v in nearest.worst_deviation_percent.items() if v > 0.01}
    comment = (f"nearest values of {args.from_params}: its levers are reproduced within "
               f"{worst:.2g} %")
    if off:
        comment += "\nfarthest: " + ", ".join(
            f"{k} {v:.1f} %" for k, v in sorted(off.items(), key=lambda kv: -kv[1])[:6])
    text = abstraction_yaml(nearest.abstraction, comment)
    if args.out is not None:
        with staged_file(args.out) as stage:
            stage.write_text(text)
        print(f"wrote {args.out}")
    print(text, end="")
    return 0
