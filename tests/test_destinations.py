"""Output destinations: nothing is written when any destination fails, special files and
symbolic links are never written through, another command's files are not overwritten
without --force, names as long as the file system allows work, and a sweep folder holds only
its current design's cases."""

import json
import os
import pathlib

import pytest

from sp7_drake.cli.main import main

REPO = pathlib.Path(__file__).resolve().parents[1]


def _sp7(capsys, *argv) -> tuple[int, str]:
    code = main([str(a) for a in argv])
    return code, capsys.readouterr().err


def _listing(folder: pathlib.Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def test_out_and_html_on_one_path_are_refused_before_any_work(tmp_path, capsys):
    for out, html in (("o", "o"), ("a/b", "a")):
        code, err = _sp7(capsys, "simulate", "--scenario", "braking", "--duration", "0.5",
                         "--out", tmp_path / out, "--html", tmp_path / html)
        assert code == 2 and "--html" in err
        assert _listing(tmp_path) == []


def test_a_replay_file_inside_the_output_folder_is_written_with_it(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["simulate", "--scenario", "braking", "--duration", "0.5", "--out", str(out),
                 "--html", str(out / "replay.html")]) == 0
    assert (out / "replay.html").stat().st_size > 1000 and (out / "summary.json").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_a_replay_file_that_cannot_be_moved_in_leaves_no_output_folder(tmp_path, capsys,
                                                                       monkeypatch):
    html = tmp_path / "replay.html"
    real_replace = os.replace

    def failing_replace(source, target, *args, **kwargs):
        if pathlib.Path(target) == html:
            raise OSError(28, "No space left on device", str(target))
        return real_replace(source, target, *args, **kwargs)

    monkeypatch.setattr(os, "replace", failing_replace)
    code, err = _sp7(capsys, "simulate", "--scenario", "braking", "--duration", "0.5",
                     "--out", tmp_path / "run", "--html", html)
    assert code == 2 and "No space left" in err
    assert _listing(tmp_path) == []


def test_an_out_folder_that_cannot_be_moved_stays_as_it_was(tmp_path, capsys, monkeypatch):
    out = tmp_path / "run"
    assert main(["mca", "--scenario", "braking", "--out", str(out)]) == 0
    before = {p: p.read_bytes() for p in out.iterdir()}
    real_rename = os.rename

    def immutable(source, target, *args, **kwargs):
        if pathlib.Path(source) == out:
            raise PermissionError(1, "Operation not permitted", str(source))
        return real_rename(source, target, *args, **kwargs)

    monkeypatch.setattr(os, "rename", immutable)
    capsys.readouterr()
    code, err = _sp7(capsys, "mca", "--scenario", "lane_change", "--out", out)
    assert code == 2 and "not permitted" in err
    assert {p: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # no .run.old.* left


def test_a_symbolic_link_out_is_refused_and_creates_nothing(tmp_path, capsys):
    link = tmp_path / "out"
    link.symlink_to(tmp_path / "elsewhere" / "deep" / "target")
    code, err = _sp7(capsys, "mca", "--scenario", "braking", "--out", link)
    assert code == 2 and "symbolic link" in err
    assert not (tmp_path / "elsewhere").exists()
    file_link = tmp_path / "set.yaml"
    file_link.symlink_to(tmp_path / "elsewhere.yaml")
    code, err = _sp7(capsys, "tune", REPO / "params" / "abstraction.yaml", "--out", file_link)
    assert code == 2 and "symbolic link" in err
    assert not (tmp_path / "elsewhere.yaml").exists()


@pytest.mark.parametrize("command", ["ik", "tune", "diagram", "html", "out"])
def test_special_files_are_never_replaced(tmp_path, capsys, command):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    argv = {
        "ik": ["ik", REPO / "examples" / "poses.csv", "--out", fifo, "--force"],
        "tune": ["tune", REPO / "params" / "abstraction.yaml", "--out", fifo, "--force"],
        "diagram": ["diagram", "--out", fifo, "--force"],
        "html": ["simulate", "--scenario", "braking", "--duration", "0.5", "--out",
                 tmp_path / "run", "--html", fifo],
        "out": ["mca", "--scenario", "braking", "--out", fifo, "--force"],
    }[command]
    code, err = _sp7(capsys, *argv)
    assert code == 2 and "FIFO" in err
    assert fifo.is_fifo() and sorted(p.name for p in tmp_path.iterdir()) == ["fifo"]


def test_urdf_keeps_a_foreign_file_and_replaces_its_own(tmp_path, capsys):
    out = tmp_path / "models"
    out.mkdir()
    (out / "sp7.urdf").write_text("<robot name='mine'/>\n")
    code, err = _sp7(capsys, "urdf", "--out", out)
    assert code == 2 and "--force" in err
    assert (out / "sp7.urdf").read_text() == "<robot name='mine'/>\n"
    assert not (out / "sp7_open_chains.urdf").exists()
    assert main(["urdf", "--out", str(out), "--force"]) == 0
    assert main(["urdf", "--out", str(out)]) == 0  # its own files: replaced
    assert (out / "sp7.urdf").read_bytes() == (REPO / "urdf" / "sp7.urdf").read_bytes()


def test_out_names_as_long_as_the_file_system_allows(tmp_path, capsys):
    limit = os.pathconf(tmp_path, "PC_NAME_MAX")
    longest = tmp_path / ("r" * limit)
    assert main(["mca", "--scenario", "braking", "--out", str(longest)]) == 0
    assert (longest / "summary.json").is_file()
    assert main(["mca", "--scenario", "lane_change", "--out", str(longest)]) == 0
    assert main(["tune", str(REPO / "params" / "abstraction.yaml"), "--out",
                 str(tmp_path / ("p" * limit))]) == 0
    capsys.readouterr()
    code, err = _sp7(capsys, "mca", "--scenario", "braking", "--out",
                     tmp_path / ("x" * (limit + 1)))
    assert code == 2 and f"allows {limit}" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["r" * limit, "p" * limit])


def _sweep(folder: pathlib.Path, values: list[float], motions: str = "[braking]") -> pathlib.Path:
    path = folder / f"sweep_{len(values)}.yaml"
    path.write_text(f"design: grid\nrun: mca\nmotions: {motions}\nduration_s: 1\ntail_s: 0\n"
                    f"factors:\n  - field: abstraction.surge.intensity\n    values: {values}\n")
    return path


def test_a_sweep_folder_holds_only_the_current_designs_cases(tmp_path, capsys):
    out = tmp_path / "sweep"
    assert main(["sweep", str(_sweep(tmp_path, [20.0, 40.0, 60.0])), "--workers", "1",
                 "--out", str(out)]) == 0
    first = {p.stem for p in (out / "cases").iterdir()}
    assert len(first) == 3
    assert main(["sweep", str(_sweep(tmp_path, [80.0])), "--workers", "1",
                 "--out", str(out)]) == 0
    cases = [json.loads(p.read_text()) for p in (out / "cases").iterdir()]
    assert [c["settings"]["abstraction.surge.intensity"] for c in cases] == [80.0]
    assert not {p.stem for p in (out / "cases").iterdir()} & first


def test_a_forced_sweep_into_another_commands_folder_leaves_none_of_its_files(tmp_path,
                                                                              capsys):
    out = tmp_path / "shared"
    assert main(["mca", "--scenario", "braking", "--out", str(out)]) == 0
    capsys.readouterr()
    code, err = _sp7(capsys, "sweep", _sweep(tmp_path, [40.0]), "--workers", "1", "--out", out)
    assert code == 2 and "--force" in err
    assert main(["sweep", str(_sweep(tmp_path, [40.0])), "--workers", "1", "--force",
                 "--out", str(out)]) == 0
    assert not (out / "reference.csv").exists() and not (out / "tilt.png").exists()
    assert (out / "results.csv").is_file() and (out / ".sp7-run").read_text() == "sweep\n"


def test_a_sweep_motion_outside_the_sweep_folder_is_refused_without_echoing_it(tmp_path,
                                                                              capsys):
    secret = tmp_path / "secret.csv"
    secret.write_text("password-hunter2,x\n1,2\n")
    inner = tmp_path / "inner"
    inner.mkdir()
    sweep = _sweep(inner, [40.0], motions="[../secret.csv]")
    code, err = _sp7(capsys, "sweep", sweep, "--workers", "1", "--out", tmp_path / "out")
    assert code == 2 and "outside the sweep file's folder" in err
    assert "hunter2" not in err and not (tmp_path / "out").exists()
