"""A generated attack on every command that reads a file or a number: what a hostile or
careless user may pass, and whether sp7 answers it cleanly.

Each attack mutates a valid input (a motion CSV, an X-Plane export, a pose or joint CSV, a
trajectory, an MCA or pipeline YAML, an option value) with text that has broken readers
before: overflowing numbers (1e309, a 5,000-digit number), values near the float maximum,
NaN, empty fields, decimal commas, binary bytes, deleted, doubled or shuffled lines, time
bases that collapse (t near 1e15) or span a day, YAML tags, duplicate keys, deep nesting,
integers beyond 64 bits; and the degenerate classes: time bases of two samples, 10 ms, a GHz
grid, subnormal steps or hour-long gaps, YAML nested past the bound in block or flow style,
constructor tags, NUL bytes in paths, sweep ranges beyond a float, a geometry that cannot
reach the box, malformed scheduler addresses, a foreign owner marker, special files (FIFO,
/dev/zero, a folder), destinations that are a FIFO, a symbolic link or a name too long, and a
zip member beyond the size bound. Every command runs in this
process (sp7_drake.cli.main.main) into a fresh output path, and is counted as

- accepted: exit 0 (the mutation left a valid input);
- rejected cleanly: exit 2 with one "error: ..." message and no traceback;
- crash: anything else (an exception, another exit code).

For every run that did not exit 0 the output path and its folder must be as they were
(no output, no staging folder): otherwise it counts as "outputs touched".

    .venv/bin/python analyses/attack_cli.py [--attacks 40] [--seed 0]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import pathlib
import random
import shutil
import sys
import tempfile
import time
import traceback
import zipfile

import numpy as np

from sp7_drake.cli.main import main as sp7
from sp7_drake.mca.params import neutral_pose
from sp7_drake.mechanism.geometry import Sp7Geometry, leg_vectors
from sp7_drake.mechanism.kinematics import inverse_kinematics
from sp7_drake.motion.scenarios import make_scenario
from sp7_drake.outputs import write_csv

HOSTILE_NUMBERS = ("1e309", "-1e309", "9" * 5000, "1.7976931348623157e308", "-1e308", "nan",
                   "inf", "", "abc", "1,5", "0x10", "1e15", "-0", "1e-320", "NaN", "+-1")
HOSTILE_YAML = ("!custom 125", "1e309", "9223372036854775808", "[" * 2000 + "]" * 2000,
                "{a: 1, a: 2}", "-1", "0", ".nan", ".inf", "'text'", "null", "[]", "{}",
                "\xff\xfe", "1e-300", "&a [*a]")


def _motion_csv(folder: pathlib.Path) -> pathlib.Path:
    signal = make_scenario("braking", 125.0)
    path = folder / "motion.csv"
    write_csv(path, np.column_stack([signal.t[:500], signal.values[:500]]),
              ("t", "fx", "fy", "fz", "wx", "wy", "wz"))
    return path


def _poses_csv(folder: pathlib.Path) -> tuple[pathlib.Path, pathlib.Path]:
    legs = leg_vectors(Sp7Geometry())
    t = np.arange(40) * 0.01
    poses = np.tile(neutral_pose(), (40, 1))
    poses[:, 0] += 0.02 * np.sin(t * 5)
    joints, _ = inverse_kinematics(legs, poses)
    pose_path, joint_path = folder / "poses.csv", folder / "joints.csv"
    write_csv(pose_path, np.column_stack([t, poses]),
              ("t", "x", "y", "z", "roll", "pitch", "yaw"))
    write_csv(joint_path, np.column_stack([t, joints]),
              ("t",) + tuple(f"crank_{i}" for i in range(6)) + ("seat_yaw",))
    return pose_path, joint_path


def _trajectory_csv(folder: pathlib.Path) -> pathlib.Path:
    t = np.arange(60) * 0.01
    rows = np.column_stack([t, 0.5 + 0.1 * t, -0.5 + 0 * t, 1.25 + 0 * t, np.ones(60),
                            np.zeros(60), np.zeros(60), np.zeros(60)])
    path = folder / "trajectory.csv"
    write_csv(path, rows, ("t", "x", "y", "z", "qw", "qx", "qy", "qz"))
    return path


def mutate_table(text: str, rng: random.Random) -> str:
    """One to three mutations of a CSV's text."""
    lines = text.splitlines()
    for _ in range(rng.randint(1, 3)):
        if len(lines) < 2:
            break
        kind = rng.randrange(8)
        k = rng.randrange(1, len(lines))
        if kind <= 2:
            fields = lines[k].split(",")
            fields[rng.randrange(len(fields))] = rng.choice(HOSTILE_NUMBERS)
            lines[k] = ",".join(fields)
        elif kind == 3:
            del lines[k]
        elif kind == 4:
            lines.insert(k, lines[k])
        elif kind == 5:
            lines.insert(k, "")
        elif kind == 6:
            t_new = rng.choice(("1e15", "86400", "-5", "1e9"))
            fields = lines[k].split(",")
            fields[0] = t_new
            lines[k] = ",".join(fields)
        else:
            lines = lines[:k]
    return "\n".join(lines) + "\n"


SMALL_SWEEP = """\
design: grid
run: mca
samples: 2
motions: [braking]
duration_s: 1
tail_s: 0
factors:
  - field: abstraction.surge.intensity
    values: [40]
"""


def mutate_yaml(text: str, rng: random.Random) -> str:
    """A value (or the whole document) of a YAML file replaced by a hostile one."""
    lines = text.splitlines()
    candidates = [i for i, line in enumerate(lines) if ":" in line and not line.lstrip().startswith("#")]
    if rng.random() < 0.1:
        return rng.choice(HOSTILE_YAML) + "\n"
    k = rng.choice(candidates)
    key = lines[k].split(":", 1)[0]
    lines[k] = f"{key}: {rng.choice(HOSTILE_YAML + HOSTILE_NUMBERS)}"
    if rng.random() < 0.2:
        lines.insert(k, lines[k])
    return "\n".join(lines) + "\n"


def attacks(folder: pathlib.Path, count: int, rng: random.Random):
    """(name, argv, out path) of count attacks per target."""
    motion = _motion_csv(folder)
    poses, joints = _poses_csv(folder)
    trajectory = _trajectory_csv(folder)
    repo = pathlib.Path(__file__).resolve().parents[1]
    mca_yaml = (repo / "params" / "classical_mca.yaml").read_text()
    pipeline_yaml = (repo / "diagrams" / "sp7_mca_only.yaml").read_text()
    perception_yaml = (repo / "params" / "perception.yaml").read_text()
    abstraction_yaml = (repo / "params" / "abstraction.yaml").read_text()
    sweep_yaml = SMALL_SWEEP
    run_dir = folder / "run"
    run_one(["mca", "--scenario", "braking", "--out", str(run_dir)])
    zip_bomb = _zip_bomb(folder)
    n = 0

    def write(text: str, suffix: str) -> pathlib.Path:
        nonlocal n
        n += 1
        path = folder / f"attack_{n}{suffix}"
        path.write_bytes(text.encode("utf-8", "surrogateescape")
                         if "\xff" not in text else text.encode("latin-1", "replace"))
        return path

    def out() -> pathlib.Path:
        return folder / f"out_{n}_{rng.randrange(10**9)}"

    for _ in range(count):
        f = write(mutate_table(motion.read_text(), rng), ".csv")
        o = out()
        yield "mca motion csv", ["mca", str(f), "--out", str(o)], o
        f = write(mutate_table(poses.read_text(), rng), ".csv")
        o = out()
        yield "ik poses csv", ["ik", str(f), "--out", str(o)], o
        f = write(mutate_table(joints.read_text(), rng), ".csv")
        o = out()
        yield "fk joints csv", ["fk", str(f), "--out", str(o)], o
        f = write(mutate_table(trajectory.read_text(), rng), ".csv")
        o = out()
        yield "vive-eval trajectory", ["vive-eval", "--device", "tracker", "--reference",
                                       str(f), "--out", str(o)], o
        f = write(mutate_yaml(mca_yaml, rng), ".yaml")
        o = out()
        yield "mca params yaml", ["mca", "--scenario", "braking", "--params", str(f),
                                  "--out", str(o)], o
        text = mutate_yaml(pipeline_yaml, rng).replace("../params/", str(repo / "params") + "/")
        f = write(text, ".yaml")
        o = out()
        yield "simulate pipeline yaml", ["simulate", str(f), "--duration", "0.5",
                                         "--out", str(o)], o
        f = write(mutate_yaml(perception_yaml, rng), ".yaml")
        o = out()
        yield "mca perception yaml", ["mca", "--scenario", "lane_change", "--perception", str(f),
                                      "--out", str(o)], o
        broken = folder / f"run_{n}"
        shutil.copytree(run_dir, broken)
        victim = rng.choice(["vehicle.csv", "reference.csv"])
        (broken / victim).write_text(mutate_table((run_dir / victim).read_text(), rng))
        o = out()
        yield "perceive run folder", ["perceive", str(broken), "--out", str(o)], o
        f = write(mutate_yaml(abstraction_yaml, rng), ".yaml")
        o = out()
        yield "tune abstraction yaml", ["tune", str(f), "--out", str(o) + ".yaml"], \
            pathlib.Path(str(o) + ".yaml")
        f = write(mutate_yaml(mca_yaml, rng), ".yaml")
        o = out()
        yield "tune --from params", ["tune", "--from", str(f), "--out", str(o) + ".yaml"], \
            pathlib.Path(str(o) + ".yaml")
        f = write(mutate_yaml(sweep_yaml, rng), ".yaml")
        o = out()
        yield "sweep yaml", ["sweep", str(f), "--workers", "1", "--out", str(o)], o
        value = rng.choice(HOSTILE_NUMBERS)
        o = out()
        yield "mca --tail", ["mca", "--scenario", "braking", "--tail", value, "--out", str(o)], o
        o = out()
        yield "simulate --duration", ["simulate", "diagrams/sp7_mca_only.yaml", "--duration",
                                      value, "--out", str(o)], o
        o = out()
        yield "vive-eval --seed", ["vive-eval", "--device", "hmd", "--reference",
                                   str(trajectory), "--seed", rng.choice(
                                       ("9223372036854775808", "-1", "1e3", value)),
                                   "--out", str(o)], o
        yield from degenerate_attacks(folder, rng, write, out, repo, zip_bomb, poses)


DEGENERATE_TIMES = ("two samples", "10 ms", "1 GHz grid", "subnormal steps", "long gap",
                    "three rows over 600 s")


def _degenerate_motion(kind: str, rng: random.Random) -> str:
    """A motion CSV whose time base is degenerate in the way named by kind."""
    if kind == "two samples":
        t = [0.0, rng.uniform(1e-4, 0.015)]
    elif kind == "10 ms":
        t = list(np.linspace(0.0, rng.uniform(0.001, 0.0159), rng.randint(3, 20)))
    elif kind == "1 GHz grid":
        t = list(np.arange(rng.randint(3, 3000)) * rng.choice((1e-9, 1e-12, 1e-7)))
    elif kind == "subnormal steps":
        t = list(np.arange(rng.randint(3, 50)) * 5e-324)
    elif kind == "long gap":
        gap = rng.choice((10.5, 60.0, 3600.0, 4 * 3600.0 - 10))
        t = list(np.arange(50) * 0.01) + list(0.49 + gap + np.arange(50) * 0.01)
    else:
        t = [0.0, 300.0, 600.0]
    rows = ["t,fx,fy,fz,wx,wy,wz"] + [f"{x!r},0,0,9.80665,0,0,0" for x in t]
    return "\n".join(rows) + "\n"


DEEP_YAML = {"block list": lambda n: "- " * n + "x\n",
             "block keys": lambda n: "? " * n + "x\n",
             "flow": lambda n: "[" * n + "]" * n + "\n",
             "indented": lambda n: "".join("  " * k + f"k{k}:\n" for k in range(n)) + "  " * n
             + "x: 1\n"}
HOSTILE_TAGS = ("!!python/name:os.system", "!!python/object/apply:os.system ['true']",
                "!!binary aGVsbG8=", "!!set {a: null}", "!!timestamp 2001-12-14", "!custom")
SCHEDULERS = ("tcp://::::", "tcp://host", "tcp://h:99999", "tcp://h:0", "http://h:8786",
              "tcp://h:1/x", "tcp://a@h:1", "tcp://[::1", "tcp://" + "h" * 300 + ":1")


def degenerate_attacks(folder: pathlib.Path, rng: random.Random, write, out, repo, zip_bomb,
                       poses_file):
    """(name, argv, out path) of one attack per degenerate class: time bases, deep YAML,
    constructor tags, NUL bytes in paths, float-overflowing ranges, an unreachable geometry,
    scheduler addresses, a foreign owner marker, special files, destinations that are a FIFO,
    a symbolic link or too long a name, and an oversized zip member."""
    kind = rng.choice(DEGENERATE_TIMES)
    f = write(_degenerate_motion(kind, rng), ".csv")
    o = out()
    yield f"time base: {kind}", [rng.choice(("mca", "simulate")), str(f), "--out", str(o)], o
    style = rng.choice(sorted(DEEP_YAML))
    f = write(DEEP_YAML[style](rng.randint(201, 2000)), ".yaml")
    o = out()
    option = rng.choice(("--params", "--perception"))
    yield f"deep yaml: {style}", ["mca", "--scenario", "braking", option, str(f),
                                  "--out", str(o)], o
    f = write(f"design: grid\nrun: mca\nmotions: [{rng.choice(HOSTILE_TAGS)} braking]\n"
              "factors:\n  - field: abstraction.surge.intensity\n    values: [40]\n", ".yaml")
    o = out()
    yield "yaml tag", ["sweep", str(f), "--workers", "1", "--out", str(o)], o
    f = write('design: grid\nrun: mca\nmca_params: "a\\0b.yaml"\nmotions: ["c\\0d.csv"]\n'
              "factors:\n  - field: abstraction.surge.intensity\n    values: [40]\n", ".yaml")
    o = out()
    yield "nul in a yaml path", ["sweep", str(f), "--workers", "1", "--out", str(o)], o
    low = -rng.choice((1e308, 1.7976931348623157e308, 9e307))
    f = write("design: random\nrun: mca\nsamples: 2\nmotions: [braking]\nfactors:\n"
              "  - field: mca.translational.surge.highpass_poles_rad_s[0]\n"
              f"    range: [{low!r}, {-low!r}]\n", ".yaml")
    o = out()
    yield "sweep range beyond a float", ["sweep", str(f), "--workers", "1", "--out", str(o)], o
    geometry = write(f"home_height_m: {rng.choice((2, 10, 1e3))}\n", ".yaml")
    text = (repo / "diagrams" / "sp7_full.yaml").read_text()
    text = text.replace("../params/sp7_geometry.yaml", str(geometry))
    f = write(text.replace("../params/", str(repo / "params") + "/"), ".yaml")
    o = out()
    yield "unreachable geometry", ["simulate", str(f), "--scenario", "braking", "--duration",
                                   "0.5", "--out", str(o)], o
    sweep = write(SMALL_SWEEP, ".yaml")
    o = out()
    yield "scheduler address", ["sweep", str(sweep), "--scheduler", rng.choice(SCHEDULERS),
                                "--out", str(o)], o
    o = out()
    o.mkdir()
    (o / ".sp7-run").write_bytes(rng.choice((b"\xff\xfe", b"mca\xff", b"\x00" * 100,
                                             b"m" * 10_000)))
    (o / "theirs.txt").write_text("not sp7's")
    yield "foreign owner marker", ["mca", "--scenario", "braking", "--out", str(o)], o
    fifo = folder / f"fifo_{rng.randrange(10**9)}"
    os.mkfifo(fifo)
    special = rng.choice(("/dev/zero", "/dev/null", str(fifo), str(folder)))
    o = out()
    yield "special file", rng.choice((["mca", special], ["replay", special],
                                      ["mca", "--scenario", "braking", "--params", special],
                                      ["ik", special])) + ["--out", str(o)], o
    kind = rng.choice(("fifo", "symlink", "dangling symlink", "long name"))
    if kind == "fifo":
        o = folder / f"fifo_out_{rng.randrange(10**9)}"
        os.mkfifo(o)
    elif kind.endswith("symlink"):
        o = folder / f"link_{rng.randrange(10**9)}"
        o.symlink_to(folder / "run" if kind == "symlink" else folder / "nowhere" / "deep")
    else:
        o = folder / ("n" * (os.pathconf(folder, "PC_NAME_MAX") + 1))
    command = rng.choice((["mca", "--scenario", "braking"], ["tune", str(repo / "params" /
                                                                         "abstraction.yaml")],
                          ["ik", str(poses_file)], ["diagram"]))
    yield f"destination: {kind}", [*command, "--out", str(o), "--force"], o
    o = out()
    yield "zip member beyond the bound", ["mca", str(zip_bomb), "--format",
                                          rng.choice(("phyphox", "sensor-logger")),
                                          "--out", str(o)], o


def _zip_bomb(folder: pathlib.Path) -> pathlib.Path:
    """A zip of about 0.3 MB whose one CSV member declares (and holds) 257 MB."""
    from sp7_drake.bounded_read import MAX_INPUT_BYTES

    path = folder / "bomb.zip"
    block = b"0" * (1 << 20)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name in ("Accelerometer.csv", "Gyroscope.csv"):
            with z.open(name, "w", force_zip64=True) as member:
                for _ in range(MAX_INPUT_BYTES // len(block) + 1):
                    member.write(block)
    return path


TARGETS = 14 + 11


def run_one(argv: list[str]) -> tuple[int | None, str]:
    """(exit code or None for an exception, stderr)."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = sp7(argv)
        except SystemExit as e:  # argparse rejects options with exit 2
            code = e.code if isinstance(e.code, int) else 1
        except Exception:  # noqa: BLE001 - counting crashes is the point
            traceback.print_exc(file=err)
            return None, err.getvalue()
    return code, err.getvalue()


def _snapshot(path: pathlib.Path):
    """What is at path: None, a file's bytes, or a folder's names and bytes."""
    if not os.path.lexists(path):
        return None
    if path.is_symlink() or not (path.is_file() or path.is_dir()):
        return ("special", os.lstat(path).st_mode)
    if path.is_file():
        return path.read_bytes()
    return sorted((p.name, p.read_bytes() if p.is_file() else None) for p in path.iterdir())


def run_attacks(count: int, seed: int = 0, keep: pathlib.Path | None = None,
                seconds: dict | None = None):
    """(counts, crashes) of count attacks per target; crashes lists (target, argv, last
    line of the error); seconds, if given, gets the longest run of each target [s]."""
    rng = random.Random(seed)
    seconds = {} if seconds is None else seconds
    counts = {"accepted": 0, "rejected cleanly": 0, "crash": 0, "outputs touched": 0}
    crashes = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = pathlib.Path(tmp) if keep is None else keep
        folder.mkdir(parents=True, exist_ok=True)
        for name, argv, out in attacks(folder, count, rng):
            before, out_before = sorted(p.name for p in folder.iterdir()), _snapshot(out)
            started = time.perf_counter()
            code, err = run_one(argv)
            seconds[name.split(":")[0]] = max(seconds.get(name.split(":")[0], 0.0),
                                              time.perf_counter() - started)
            after = sorted(p.name for p in folder.iterdir())
            if code == 0:
                counts["accepted"] += 1
                continue
            clean = code == 2 and "Traceback" not in err and err.count("error:") >= 1
            counts["rejected cleanly" if clean else "crash"] += 1
            if not clean:
                crashes.append((name, argv, err.strip().splitlines()[-1:] or [f"exit {code}"]))
            if _snapshot(out) != out_before or before != after:
                counts["outputs touched"] += 1
    return counts, crashes


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--attacks", type=int, default=40, help="attacks per target")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--keep", type=pathlib.Path, default=None,
                        help="generate the attacks in this folder and keep them")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    seconds: dict[str, float] = {}
    counts, crashes = run_attacks(args.attacks, args.seed, args.keep, seconds)
    total = sum(v for k, v in counts.items() if k != "outputs touched")
    print(f"{total} attacks on {TARGETS} targets in {time.perf_counter() - start:.0f} s: "
          + ", ".join(f"{k} {v}" for k, v in counts.items()))
    slowest = sorted(seconds.items(), key=lambda item: -item[1])[:3]
    print("longest runs: " + ", ".join(f"{name} {s:.1f} s" for name, s in slowest))
    for name, argv_, last in crashes[:10]:
        print(f"crash: {name}: {' '.join(argv_)[:160]} -> {last[0][:200]}")
    return 1 if counts["crash"] or counts["outputs touched"] else 0


if __name__ == "__main__":
    sys.exit(main())
