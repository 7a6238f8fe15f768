"""`sp7 urdf`: write SP7's URDF models (urdf/sp7.urdf, urdf/sp7_open_chains.urdf) from a
geometry."""

from __future__ import annotations

import pathlib

from sp7_drake.cli.kinematics import add_geometry_option, geometry_of


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "urdf", help="write the URDF models from a geometry",
        description="Write sp7.urdf (closed loops, drake: tags) and sp7_open_chains.urdf "
                    "(each ball joint as three revolutes, for pinocchio) from a geometry.")
    add_geometry_option(p)
    p.add_argument("--out", type=pathlib.Path, default=pathlib.Path("urdf"), metavar="DIR",
                   help="output folder (default: urdf)")
    p.add_argument("--force", action="store_true",
                   help="replace sp7.urdf and sp7_open_chains.urdf in --out even when "
                        "`sp7 urdf` did not write them")


def run(args) -> int:
    from sp7_drake.cli.errors import ArgumentError
    from sp7_drake.cli.simulate import check_file_destination
    from sp7_drake.mechanism.urdf import MODEL_FILES, written_by_sp7, write_models

    if args.out.exists() and not args.out.is_dir():
        raise ArgumentError(f"--out {args.out}: exists and is not a folder")
    for name in MODEL_FILES:
        path = args.out / name
        check_file_destination(path, "--out", (args.geometry,))
        if path.exists() and not args.force and not written_by_sp7(path):
            raise ArgumentError(f"--out {args.out}: {name} there was not written by `sp7 "
                                "urdf`; give --force to replace it")
    for path in write_models(geometry_of(args.geometry), args.out):
        print(f"wrote {path}")
    return 0
