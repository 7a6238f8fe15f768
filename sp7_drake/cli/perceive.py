"""`sp7 perceive`: the cueing judge alone, on the output folder of `sp7 mca` or `sp7 simulate`."""

from __future__ import annotations

import argparse
import json
import pathlib

from sp7_drake.cli.kinematics import add_geometry_option, geometry_of
from sp7_drake.cli.mca import add_force_option, add_perception_option, check_output_folder, \
    load_perception


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "perceive", help="judge the cueing of an earlier run (vestibular models)",
        description="Run the cueing judge on the output folder of `sp7 mca` or `sp7 simulate`: "
                    "what the person would perceive in the vehicle (vehicle.csv) against what "
                    "they perceive on the platform (the plant's true pose, platform.csv, when "
                    "the folder has it; else the MCA reference, reference.csv).",
        epilog="writes perception.json (the summary's perception block), perception.csv, "
               "perception.png into --out", formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run", type=pathlib.Path, metavar="RUN_DIR",
                   help="the output folder of `sp7 mca` or `sp7 simulate`")
    add_perception_option(p)
    add_geometry_option(p)
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR",
                   help="folder for perception.json, perception.csv and perception.png")
    add_force_option(p)


def run(args) -> int:
    from sp7_drake.outputs import json_safe, staged_output
    from sp7_drake.perception.report import folder_motion, perception_line, write_perception

    check_output_folder(args.out, "perceive", args.force)
    params = load_perception(args)
    geometry = geometry_of(args.geometry)
    t, vehicle, poses, which = folder_motion(args.run)
    with staged_output(args.out, "perceive") as stage:
        block = write_perception(stage, params, t, vehicle, poses, geometry.seat_height_m,
                                 f"{args.run}", vehicle_file=False)
        block.update({"run": str(args.run), "platform_motion": which})
        (stage / "perception.json").write_text(
            json.dumps(json_safe(block), indent=2, allow_nan=False) + "\n")
    print(f"{args.run}: judged on {which}")
    print(perception_line(block))
    print(f"wrote {args.out}/perception.json, perception.csv, perception.png")
    return 0
