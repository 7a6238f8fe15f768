"""`sp7 ik` and `sp7 fk`: the mechanism's kinematics on CSV files of poses or joint angles."""

from __future__ import annotations

import argparse
import pathlib

from sp7_drake.cli.simulate import add_file_force_option, check_file_destination


def add_parser(subparsers) -> None:
    for name, what, columns_in, columns_out in (
            ("ik", "inverse kinematics: platform poses -> joint angles",
             "t,x,y,z,roll,pitch,yaw (s, m, rad; Drake RollPitchYaw of the seat)",
             "t,crank_0,...,crank_5,seat_yaw (s, rad)"),
            ("fk", "forward kinematics: joint angles -> platform poses",
             "t,crank_0,...,crank_5,seat_yaw (s, rad)",
             "t,x,y,z,roll,pitch,yaw (s, m, rad)")):
        p = subparsers.add_parser(
            name, help=what, description=f"{what[0].upper()}{what[1:]} of the SP7 hexapod "
            "and its seat-yaw axis. The hexapod carries x, y, z, roll, pitch (its own yaw 0); "
            "the seat joint carries yaw.",
            epilog=f"input columns: {columns_in}\noutput columns: {columns_out}\n"
                   "A row that cannot be solved is an error naming its line "
                   "(exit 2, nothing written).",
            formatter_class=argparse.RawDescriptionHelpFormatter)
        p.add_argument("input", type=pathlib.Path, metavar="INPUT.csv",
                       help=f"the CSV to read: {columns_in}")
        p.add_argument("--out", type=pathlib.Path, required=True, metavar="OUTPUT.csv",
                       help="the CSV to write (not the input; an existing file only with "
                            "--force)")
        add_geometry_option(p)
        add_file_force_option(p)


def add_geometry_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--geometry", type=pathlib.Path, metavar="FILE",
                        help="mechanism geometry YAML (fields missing from it keep the "
                             "defaults of params/sp7_geometry.yaml)")


def geometry_of(path: pathlib.Path | None):
    """The geometry in path, or the built-in one."""
    from sp7_drake.mechanism.geometry import Sp7Geometry
    from sp7_drake.mechanism.loading import load_geometry

    return load_geometry(path) if path is not None else Sp7Geometry()


def run_ik(args) -> int:
    from sp7_drake.mechanism.geometry import leg_vectors
    from sp7_drake.mechanism.joint_io import poses_to_joints

    check_file_destination(args.out, "--out", (args.input, args.geometry), args.force)
    rows = poses_to_joints(leg_vectors(geometry_of(args.geometry)), args.input, args.out)
    print(f"wrote {args.out}: {rows} rows of joint angles")
    return 0


def run_fk(args) -> int:
    from sp7_drake.mechanism.geometry import leg_vectors
    from sp7_drake.mechanism.joint_io import joints_to_poses

    check_file_destination(args.out, "--out", (args.input, args.geometry), args.force)
    geometry = geometry_of(args.geometry)
    rows = joints_to_poses(leg_vectors(geometry), args.input, args.out, geometry.home_height_m)
    print(f"wrote {args.out}: {rows} rows of poses")
    return 0
