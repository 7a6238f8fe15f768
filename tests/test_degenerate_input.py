"""Degenerate and hostile inputs that once crashed a command: each is refused with exit 2, one
`error:` line naming the file, field or argument, no traceback and nothing written."""

import os
import pathlib
import signal
import zipfile

import numpy as np
import pytest

from conftest import sp7
from sp7_drake.cli.main import main
from sp7_drake.outputs import write_csv

HEADER = ("t", "fx", "fy", "fz", "wx", "wy", "wz")


def _motion(path: pathlib.Path, t) -> pathlib.Path:
    t = np.asarray(t, dtype=float)
    rows = np.column_stack([t, np.zeros((len(t), 2)), np.full(len(t), 9.80665),
                            np.zeros((len(t), 3))])
    write_csv(path, rows, HEADER)
    return path


def _refused(capsys, argv, *needles, out: pathlib.Path | None = None) -> str:
    """Run sp7 in this process; assert exit 2, a one-line error holding the needles, no
    traceback, and no output at out."""
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.startswith("error:")]
    assert len(lines) == 1, err
    for needle in needles:
        assert needle in lines[0], lines[0]
    if out is not None:
        assert not out.exists()
        assert not [p for p in out.parent.iterdir() if p.name.startswith(f".{out.name}.")]
    return lines[0]


@pytest.mark.parametrize("t", [
    [0.0, 0.01],                       # two samples
    [0.0, 0.005, 0.01],                # three samples, but only 2 MCA periods' span
    np.arange(2000) * 1e-9,            # a 1 GHz time grid
    np.arange(20) * 5e-324,            # subnormal time steps
], ids=["two-samples", "10-ms", "1-GHz", "subnormal"])
def test_motions_too_short_or_too_dense_are_refused(tmp_path, capsys, t):
    path = _motion(tmp_path / "m.csv", t)
    out = tmp_path / "out"
    _refused(capsys, ["mca", path, "--out", out], "m.csv", out=out)


def test_an_excerpt_of_10_ms_is_refused(tmp_path, capsys):
    path = _motion(tmp_path / "m.csv", np.arange(500) * 0.008)
    out = tmp_path / "out"
    _refused(capsys, ["mca", path, "--start", "1.0", "--end", "1.01", "--out", out],
             "m.csv", "samples", out=out)


def test_a_gap_longer_than_the_bound_is_refused_not_interpolated(tmp_path, capsys):
    from sp7_drake.motion.signal import MAX_GAP_S

    t = np.concatenate([np.arange(100) * 0.01, 0.99 + 3600 + np.arange(100) * 0.01])
    path = _motion(tmp_path / "m.csv", t)
    out = tmp_path / "out"
    line = _refused(capsys, ["simulate", path, "--out", out], "m.csv", "gap", out=out)
    assert f"at most {MAX_GAP_S:g} s" in line
    three_rows = _motion(tmp_path / "three.csv", [0.0, 300.0, 600.0])
    _refused(capsys, ["mca", three_rows, "--out", out], "three.csv", "gap", out=out)


def test_judging_a_run_of_two_samples_is_refused(tmp_path, capsys):
    run = tmp_path / "run"
    run.mkdir()
    _motion(run / "vehicle.csv", [0.0, 0.008])
    write_csv(run / "platform.csv", np.zeros((2, 7)) + [[0.0], [0.008]],
              ("t", "x", "y", "z", "roll", "pitch", "yaw"))
    out = tmp_path / "judged"
    _refused(capsys, ["perceive", run, "--out", out], "vehicle.csv", "at least 3", out=out)


def test_judging_a_run_of_subnormal_steps_is_refused(tmp_path, capsys):
    run = tmp_path / "run"
    run.mkdir()
    t = np.arange(10) * 5e-324
    _motion(run / "vehicle.csv", t)
    write_csv(run / "platform.csv", np.column_stack([t, np.zeros((10, 6))]),
              ("t", "x", "y", "z", "roll", "pitch", "yaw"))
    out = tmp_path / "judged"
    _refused(capsys, ["perceive", run, "--out", out], "vehicle.csv", out=out)


DEEP = {"block-list": "- " * 900 + "x\n", "block-keys": "? " * 900 + "x\n",
        "flow": "[" * 900 + "]" * 900 + "\n", "indented": "".join(
            "  " * k + f"k{k}:\n" for k in range(400)) + "  " * 400 + "x: 1\n"}


@pytest.mark.parametrize("kind", sorted(DEEP))
def test_deep_yaml_is_refused_in_block_and_flow_style(tmp_path, capsys, kind):
    path = tmp_path / "deep.yaml"
    path.write_text(DEEP[kind])
    out = tmp_path / "out"
    _refused(capsys, ["mca", "--scenario", "braking", "--params", path, "--out", out],
             "deep.yaml", "nests deeper than", out=out)


def test_a_constructor_tag_on_a_string_field_is_refused(tmp_path, capsys):
    path = tmp_path / "sweep.yaml"
    path.write_text("design: grid\nrun: mca\nmotions: [!!python/name:os.system braking]\n"
                    "factors:\n  - field: abstraction.surge.intensity\n    values: [40]\n")
    out = tmp_path / "out"
    _refused(capsys, ["sweep", path, "--out", out], "sweep.yaml:3", "python/name", out=out)


def test_a_nul_byte_in_a_path_inside_a_yaml_is_refused(tmp_path, capsys):
    path = tmp_path / "sweep.yaml"
    path.write_text('design: grid\nrun: mca\nmca_params: "a\\0b.yaml"\nmotions: [braking]\n'
                    "factors:\n  - field: abstraction.surge.intensity\n    values: [40]\n")
    out = tmp_path / "out"
    _refused(capsys, ["sweep", path, "--out", out], "b.yaml", out=out)


def test_a_yaml_larger_than_the_bound_is_refused_before_parsing(tmp_path, capsys):
    from sp7_drake.config import MAX_YAML_BYTES

    path = tmp_path / "big.yaml"
    path.write_text("motions:\n" + "  - braking\n" * (MAX_YAML_BYTES // 12 + 10))
    out = tmp_path / "out"
    _refused(capsys, ["sweep", path, "--out", out], "big.yaml", "bytes", out=out)


def test_a_random_range_wider_than_a_float_is_refused(tmp_path, capsys):
    path = tmp_path / "sweep.yaml"
    path.write_text("design: random\nrun: mca\nsamples: 2\nmotions: [braking]\nfactors:\n"
                    "  - field: mca.translational.surge.highpass_poles_rad_s[0]\n"
                    "    range: [-1e308, 1e308]\n")
    out = tmp_path / "out"
    _refused(capsys, ["sweep", path, "--out", out], "sweep.yaml", "range", out=out)


def test_a_geometry_that_cannot_reach_the_box_is_refused(tmp_path, capsys):
    repo = pathlib.Path(__file__).resolve().parents[1]
    geometry = tmp_path / "tall.yaml"
    geometry.write_text("home_height_m: 10\n")
    pipeline = tmp_path / "pipeline.yaml"
    text = (repo / "diagrams" / "sp7_full.yaml").read_text()
    text = text.replace("../params/sp7_geometry.yaml", str(geometry))
    pipeline.write_text(text.replace("../params/", str(repo / "params") + "/"))
    out = tmp_path / "out"
    _refused(capsys, ["simulate", pipeline, "--scenario", "braking", "--duration", "1",
                      "--out", out], "tall.yaml", "reach", out=out)


@pytest.mark.parametrize("address", ["tcp://::::", "tcp://host", "tcp://h:99999", "tcp://[::1",
                                     "http://h:8786", "tcp://h:1/x"])
def test_a_malformed_scheduler_address_is_refused_up_front(tmp_path, capsys, address):
    path = tmp_path / "sweep.yaml"
    path.write_text("design: grid\nrun: mca\nmotions: [braking]\nfactors:\n"
                    "  - field: abstraction.surge.intensity\n    values: [40]\n")
    out = tmp_path / "out"
    _refused(capsys, ["sweep", path, "--scheduler", address, "--out", out], "--scheduler",
             out=out)


def test_a_non_utf8_owner_marker_is_a_foreign_folder(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / ".sp7-run").write_bytes(b"\xff\xfe\x00")
    (out / "theirs.txt").write_text("keep")
    _refused(capsys, ["mca", "--scenario", "braking", "--out", out], "--out")
    assert sorted(p.name for p in out.iterdir()) == [".sp7-run", "theirs.txt"]


def test_special_files_are_refused_without_reading(tmp_path, capsys):
    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)
    out = tmp_path / "out"
    for argv, needle in [(["mca", "/dev/zero"], "character device"),
                         (["mca", fifo], "FIFO"),
                         (["mca", "--scenario", "braking", "--params", fifo], "FIFO"),
                         (["replay", "/dev/zero"], "character device"),
                         (["mca", tmp_path], "directory")]:
        _refused(capsys, [*argv, "--out", out], needle, out=out)


def test_a_zip_member_declaring_more_than_the_bound_is_refused(tmp_path, capsys):
    from sp7_drake.bounded_read import MAX_INPUT_BYTES

    path = tmp_path / "bomb.zip"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        with z.open("Accelerometer.csv", "w", force_zip64=True) as member:
            block = b"0" * (1 << 20)
            for _ in range(MAX_INPUT_BYTES // len(block) + 1):
                member.write(block)
    assert path.stat().st_size < 2_000_000
    out = tmp_path / "out"
    _refused(capsys, ["mca", path, "--format", "phyphox", "--out", out], "bomb.zip",
             "bytes", out=out)


def test_sigterm_inside_a_library_callback_ends_the_run_as_terminated(tmp_path, monkeypatch,
                                                                     capsys):
    """A SystemExit raised by the SIGTERM handler inside a library that turns it into
    another exception (as matplotlib's callbacks may): exit 143, nothing written."""
    import sp7_drake.mca.report as report

    def plotting(*_args, **_kwargs):
        try:
            os.kill(os.getpid(), signal.SIGTERM)
            signal.sigtimedwait([], 0.1)  # let the handler run here
        except SystemExit:
            raise TypeError("a library swallowed the exit") from None

    monkeypatch.setattr(report, "figures", plotting, raising=True)
    out = tmp_path / "out"
    assert main(["mca", "--scenario", "braking", "--out", str(out)]) == 128 + signal.SIGTERM
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out.")]


def test_refusals_hold_for_the_installed_command(tmp_path):
    """One class through the real program: exit 2, the message, no traceback."""
    path = _motion(tmp_path / "m.csv", [0.0, 0.01])
    result = sp7("mca", str(path), "--out", str(tmp_path / "out"))
    assert result.returncode == 2, result.stderr
    assert "error: " in result.stderr and "Traceback" not in result.stderr
