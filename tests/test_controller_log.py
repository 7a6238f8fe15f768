"""The reader of the real controller's logs (SP7MotionData-*.log): every variant the lab's
GUI wrote, and damaged files named by file and line."""

import pathlib

import numpy as np
import pytest

from sp7_drake.input_errors import InputFileError
from sp7_drake.replay.log import FIELDS, HEADER, read_controller_log

REPO = pathlib.Path(__file__).resolve().parents[1]
DATA = REPO / "data" / "sp7_controller_logs"
HEADER_LINE = "#" + ",".join(HEADER)
EPOCH_HEADER = HEADER_LINE + ", #EpochTimeStampMS"


def row(clock, q7=0.0, qdot7=0.0, qref7=0.0, qdotref7=0.0, z=0.400985717773438):
    """One frame as the GUI writes it: ', ' before every rate, ',' before every angle."""
    joints = [(1.52587890625E-05, 0.0, -0.0001068115234375, 0.0)] * 6 + [(q7, qdot7, qref7,
                                                                         qdotref7)]
    cells = [f"{clock}"]
    for q, qd, qr, qdr in joints:
        cells += [f"{q!r}", f" {qd!r}", f"{qr!r}", f" {qdr!r}"]
    echo = [0.0, 0.0, 0.0, 0.0, z, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    cells += [f"{v!r}" if i % 2 == 0 else f" {v!r}" for i, v in enumerate(echo)]
    return ",".join(cells)


def write(tmp_path, lines, name="log.log", end="\n", last_end=True):
    path = tmp_path / name
    text = end.join(lines) + (end if last_end else "")
    path.write_bytes(text.encode())
    return path


def test_the_three_real_logs_read_as_the_lab_recorded_them():
    session = read_controller_log(DATA / "SP7MotionData-20220601183017.log")
    assert session.frames == 10089 and session.epoch_ms is not None
    assert session.t[-1] == pytest.approx(126.372)
    assert np.median(np.diff(session.clock_ms)) == 13.0
    assert session.qref[:, 6].max() == pytest.approx(np.radians(299.975), abs=1e-4)
    assert len(session.notes) == 1 and "line 10091: cut off" in session.notes[0]
    glued = read_controller_log(DATA / "SP7MotionData-20220601182715.log")
    assert glued.frames == 634 and glued.epoch_ms[0] == 1654100835815.0
    assert glued.echo_velocities[0, 5] == 0.0          # pdot6 split from the epoch
    old = read_controller_log(DATA / "SP7MotionData-20181127231220.log")
    assert old.frames == 1478 and old.epoch_ms is None and old.notes == ()
    assert old.echo_positions[0, 2] == pytest.approx(26279 / 65536)   # the zero pose's z


@pytest.mark.parametrize("variant", ["separate", "glued", "none"])
@pytest.mark.parametrize("end", ["\n", "\r\n"])
def test_hand_written_rows_of_every_variant(tmp_path, variant, end):
    rows = [row(1000 + 13 * k, q7=0.001 * k, qdot7=0.625 * k, qref7=0.001 * k,
                qdotref7=0.08726646) for k in range(4)]
    epochs = [1654101017990 + 13 * k for k in range(4)]
    if variant == "separate":
        lines = [EPOCH_HEADER] + [f"{r},{e}" for r, e in zip(rows, epochs)]
    elif variant == "glued":
        lines = [EPOCH_HEADER] + [f"{r}{e}" for r, e in zip(rows, epochs)]
    else:
        lines = [HEADER_LINE] + rows
    log = read_controller_log(write(tmp_path, lines, end=end))
    assert log.frames == 4 and log.notes == ()
    np.testing.assert_array_equal(log.t, [0.0, 0.013, 0.026, 0.039])
    np.testing.assert_allclose(log.q[:, 6], 0.001 * np.arange(4))
    np.testing.assert_allclose(log.qdotref[:, 6], 0.08726646)
    assert log.q[0, 0] == 1.52587890625E-05 and log.qref[0, 3] == -0.0001068115234375
    assert log.echo_positions[0, 2] == 0.400985717773438
    if variant == "none":
        assert log.epoch_ms is None
    else:
        np.testing.assert_array_equal(log.epoch_ms, epochs)


def test_a_cut_off_last_line_is_dropped_and_said(tmp_path):
    lines = [EPOCH_HEADER, row(1000) + ",1654101017990", row(1013) + ",1654101018003",
             row(1026)[:120]]
    log = read_controller_log(write(tmp_path, lines, last_end=False))
    assert log.frames == 2
    assert "line 4: cut off" in log.notes[0] and "dropped" in log.notes[0]


def test_a_glued_epoch_cut_short_on_the_last_line_is_dropped_too(tmp_path):
    lines = [EPOCH_HEADER, row(1000) + "1654101017990", row(1013) + "16541010"]
    log = read_controller_log(write(tmp_path, lines, last_end=False))
    assert log.frames == 1 and "line 3" in log.notes[0]


DAMAGED = [
    ("bad header", ["#Timestamp,q1,qdot1,q_ref1"] + [row(1000)], 1, "not an SP7 controller log header"),
    ("short row", [HEADER_LINE, row(1000), row(1013)[:80], row(1026)], 3, f"expected {FIELDS} fields"),
    ("text cell", [HEADER_LINE, row(1000), row(1013).replace("1.52587890625e-05", "abc", 1)], 3,
     "column 'q1' is not a number"),
    ("NaN", [HEADER_LINE, row(1000), row(1013, q7=float("nan"))], 3, "column 'q7' is not finite"),
    ("clock back", [HEADER_LINE, row(1000), row(1013), row(1013)], 4, "Timestamp does not increase"),
    ("beyond Q16", [HEADER_LINE, row(1000, q7=40000.0)], 2, "beyond the +-32768"),
    ("no epoch", [EPOCH_HEADER, row(1000) + "1654101017990", row(1013)], 3, "holds no 13-digit epoch"),
    ("cut off mid-file", [HEADER_LINE, row(1000), row(1013)[:50], row(1026)], 3, "expected 41 fields"),
]


@pytest.mark.parametrize("lines,line,reason", [d[1:] for d in DAMAGED], ids=[d[0] for d in DAMAGED])
def test_a_damaged_log_is_refused_naming_file_and_line(tmp_path, lines, line, reason):
    path = write(tmp_path, lines)
    with pytest.raises(InputFileError) as e:
        read_controller_log(path)
    assert e.value.line == line and reason in e.value.reason, str(e.value)
    assert str(e.value).startswith(f"{path}:{line}: ")


@pytest.mark.parametrize("content,reason", [(b"", "empty"), (b"\n\n", "empty"),
                                            (HEADER_LINE.encode() + b"\n", "no frames"),
                                            (b"\xff\xfe#T", "not text")])
def test_empty_and_binary_files_are_refused(tmp_path, content, reason):
    path = tmp_path / "x.log"
    path.write_bytes(content)
    with pytest.raises(InputFileError, match=reason):
        read_controller_log(path)


def test_a_missing_file_and_a_folder_are_refused(tmp_path):
    with pytest.raises(InputFileError, match="file not found"):
        read_controller_log(tmp_path / "none.log")
    with pytest.raises(InputFileError, match="is a directory"):
        read_controller_log(tmp_path)
