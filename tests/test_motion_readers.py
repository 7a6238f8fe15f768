"""Motion file readers: every bad input is reported as file:line: reason; the
X-Plane SP7 recording is read with the documented units and fxis mapping."""

import pickle
from pathlib import Path

import numpy as np
import pytest

from sp7_drake.motion import MotionInputError, read_motion, read_native_csv, read_xplane_sp7_csv, resample
from sp7_drake.motion.readers import read_recording
from sp7_drake.motion.signal import Gap
from sp7_drake.motion.xplane import OGL_TO_ENU, xplane_sp7_kinematics
from sp7_drake.units import DEG, STANDARD_GRAVITY

XPLANE_FILE = Path(__file__).parents[1] / "examples" / "xplane_flight.csv"
HEADER = "t,fx,fy,fz,wx,wy,wz"
ROW = "0.0,0.1,0.2,0.3,0.4,0.5,0.6"


def write(tmp_path: Path, text: str, name: str = "m.csv") -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def error_of(path, reader=read_native_csv) -> MotionInputError:
    with pytest.raises(MotionInputError) as info:
        reader(path)
    assert type(info.value) is MotionInputError
    return info.value


def good_rows(n: int, t0: float = 0.0) -> list[str]:
    return [f"{t0 + 0.01 * k:.2f},{k},0,0,0,0,0" for k in range(n)]


# --- the native format, good input -------------------------------------------------


def test_native_columns_are_mapped_by_name_in_any_order(tmp_path):
    path = write(tmp_path, "wz,t,fy,fx,wy,fz,wx\n6,0,2,1,5,3,4\n16,0.5,12,11,15,13,14\n")
    raw = read_native_csv(path)
    np.testing.assert_array_equal(raw.t, [0.0, 0.5])
    np.testing.assert_array_equal(raw.values, [[1, 2, 3, 4, 5, 6], [11, 12, 13, 14, 15, 16]])
    assert raw.source == str(path)


def test_native_accepts_bom_crlf_quotes_blank_lines_and_spaces(tmp_path):
    path = tmp_path / "m.csv"
    text = '\ufeff"t", fx ,fy,fz,wx,wy,wz\r\n0, 1e-1 ,0,0,0,0,0\r\n\r\n1,-.5,0,0,0,0,0\r\n\r\n'
    path.write_bytes(text.encode("utf-8"))
    raw = read_native_csv(path)
    np.testing.assert_array_equal(raw.t, [0.0, 1.0])
    np.testing.assert_array_equal(raw.values[:, 0], [0.1, -0.5])


def test_read_motion_dispatches_on_format(tmp_path):
    path = write(tmp_path, "\n".join([HEADER, *good_rows(3)]) + "\n")
    np.testing.assert_array_equal(read_motion(path).values, read_native_csv(path).values)
    xplane = read_motion(XPLANE_FILE, fmt="xplane-sp7")
    assert xplane.t.shape == (5186,)


def test_read_motion_rejects_unknown_format_naming_the_known_ones(tmp_path):
    with pytest.raises(ValueError) as info:
        read_motion(tmp_path / "whatever.csv", fmt="xplane")
    assert not isinstance(info.value, MotionInputError)
    assert "'xplane'" in str(info.value)
    assert "native" in str(info.value) and "xplane-sp7" in str(info.value)


# --- bad input: file level -----------------------------------------------------------


def test_missing_file(tmp_path):
    path = tmp_path / "nope.csv"
    err = error_of(path)
    assert (err.path, err.line) == (str(path), None)
    assert str(err) == f"{path}: file not found"


def test_directory_instead_of_file(tmp_path):
    err = error_of(tmp_path)
    assert err.line is None and "directory" in err.reason


@pytest.mark.parametrize("text", ["", "\n\n  \n"])
def test_empty_file(tmp_path, text):
    err = error_of(write(tmp_path, text))
    assert err.line is None
    assert str(err) == f"{tmp_path / 'm.csv'}: file is empty (no header line)"


def test_not_utf8_reports_the_line(tmp_path):
    path = tmp_path / "m.csv"
    path.write_bytes(f"{HEADER}\n{ROW}\n0.1,\xff,0,0,0,0,0\n".encode("latin-1"))
    err = error_of(path)
    assert err.line == 3 and "UTF-8" in err.reason and "0xff" in err.reason


@pytest.mark.parametrize(("rows", "found"), [(0, 0), (1, 1)])
def test_fewer_than_two_data_rows(tmp_path, rows, found):
    path = write(tmp_path, "\n".join([HEADER, *good_rows(rows)]) + "\n")
    err = error_of(path)
    assert err.line is None
    assert str(err) == f"{path}: needs at least 2 data rows, found {found}"


# --- bad input: header ------------------------------------------------------------------


def test_missing_columns_are_named(tmp_path):
    err = error_of(write(tmp_path, "t,fx,fz,wx,wy\n0,0,0,0,0\n1,0,0,0,0\n"))
    assert err.line == 1
    assert err.reason.startswith("missing column(s) 'fy', 'wz'")
    assert "t,fx,fy,fz,wx,wy,wz" in err.reason


def test_other_columns_are_ignored_and_named_once(tmp_path):
    path = write(tmp_path, f"{HEADER},speed,gear\n{ROW},3,D\n1,0,0,0,0,0,0,3,N\n")
    rec = read_recording(path, "native")
    assert rec.t.tolist() == [0.0, 1.0]
    assert any("'speed', 'gear' not read" in note for note in rec.notes)


def test_a_row_short_of_the_other_columns_is_refused_at_its_line(tmp_path):
    err = error_of(write(tmp_path, f"{HEADER},speed\n{ROW},3\n1,0,0,0,0,0,0\n"))
    assert (err.line, err.reason) == (3, "expected 8 fields, found 7")


def test_typo_is_reported_as_missing_and_unexpected(tmp_path):
    err = error_of(write(tmp_path, "t,fx,Fy,fz,wx,wy,wz\n" + ROW + "\n"))
    assert "missing column(s) 'fy'" in err.reason and "other column(s) 'Fy'" in err.reason


def test_duplicate_column(tmp_path):
    err = error_of(write(tmp_path, "t,fx,fy,fz,wx,wy,wz,fx\n"))
    assert (err.line, err.reason) == (1, "duplicate column 'fx'")


def test_header_line_number_counts_leading_blank_lines(tmp_path):
    err = error_of(write(tmp_path, "\n\nt,fx\n"))
    assert err.line == 3


# --- bad input: cells and rows ----------------------------------------------------------


def test_non_numeric_cell_message_matches_the_documented_form(tmp_path, monkeypatch):
    rows = good_rows(5)
    rows[4] = "0.05,1,abc,0,0,0,0"  # 5th data row; a blank line before it shifts it to line 7
    write(tmp_path, "\n".join([HEADER, *rows[:4], "", rows[4]]) + "\n", name="runs/x.csv")
    monkeypatch.chdir(tmp_path)
    err = error_of("runs/x.csv")
    assert str(err) == "runs/x.csv:7: column 'fy' is not a number: 'abc'"
    assert (err.path, err.line, err.reason) == ("runs/x.csv", 7, "column 'fy' is not a number: 'abc'")


@pytest.mark.parametrize("cell", ["1_0", "0x10", "1,5", "1.5e", "--1", "\u0661", "True", "1 2"])
def test_cells_that_are_not_plain_decimal_numbers(tmp_path, cell):
    rows = good_rows(4)
    rows[2] = f'0.02,0,0,"{cell}",0,0,0'
    err = error_of(write(tmp_path, "\n".join([HEADER, *rows]) + "\n"))
    assert err.line == 4
    assert err.reason == f"column 'fz' is not a number: {cell!r}"


@pytest.mark.parametrize("cell", ["nan", "NaN", "inf", "-inf", "+Infinity"])
def test_non_finite_cells(tmp_path, cell):
    rows = good_rows(4)
    rows[1] = f"0.01,0,0,0,0,{cell},0"
    err = error_of(write(tmp_path, "\n".join([HEADER, *rows]) + "\n"))
    assert (err.line, err.reason) == (3, f"column 'wy' is not finite: {cell!r}")


def test_empty_cell(tmp_path):
    rows = good_rows(4)
    rows[3] = "0.03,0,0,0,0,0,"
    err = error_of(write(tmp_path, "\n".join([HEADER, *rows]) + "\n"))
    assert (err.line, err.reason) == (5, "column 'wz' is empty")


@pytest.mark.parametrize(("row", "found"), [("0.01,0,0,0,0,0", 6), ("0.01,0,0,0,0,0,0,0", 8)])
def test_wrong_number_of_fields(tmp_path, row, found):
    rows = good_rows(4)
    rows[1] = row
    err = error_of(write(tmp_path, "\n".join([HEADER, *rows]) + "\n"))
    assert (err.line, err.reason) == (3, f"expected 7 fields, found {found}")


def test_the_first_problem_in_file_order_is_reported(tmp_path):
    rows = good_rows(8)
    rows[2] = "0.02,nan,0,0,0,0,0"  # line 4
    rows[5] = "0.05,abc,0,0,0,0,0"  # line 7
    err = error_of(write(tmp_path, "\n".join([HEADER, *rows]) + "\n"))
    assert err.line == 4 and "not finite" in err.reason


@pytest.mark.parametrize(("times", "line", "reason"), [
    ([0.0, 1.0, 2.0, 1.5, 4.0], 5, "time does not increase (1.5 s after 2.0 s)"),
    ([5.0, 4.0], 3, "time does not increase (4.0 s after 5.0 s)"),
    ([0.0, 1.0, 1.0, 1.0, 0.5], 6, "time does not increase (0.5 s after 1.0 s)"),
])
def test_time_that_goes_back_is_refused_at_its_line(tmp_path, times, line, reason):
    rows = [f"{t},0,0,0,0,0,0" for t in times]
    err = error_of(write(tmp_path, "\n".join([HEADER, *rows]) + "\n"))
    assert (err.line, err.reason) == (line, reason)


@pytest.mark.parametrize("reader, header, fmt", [
    ("native", HEADER, "{t},0.1,0.2,9.8,0,0,{w}"),
    ("xplane-sp7", "t_s,ax,ay,az,vroll,vpitch,vyaw", "{t},0,0,0,0,0,{w}"),
    ("csv", "time,ax,ay,az,gx,gy,gz", "{t},0,0,1,0,0,{w}"),
])
def test_every_reader_drops_a_repeated_row_and_refuses_a_repeated_stamp_with_other_values(
        tmp_path, reader, header, fmt):
    """One policy: loggers write a tick twice (FlightGear's logger often does)."""
    from sp7_drake.motion.options import ReadOptions, parse_columns, parse_units

    options = ReadOptions(columns=parse_columns("t=time,fx=ax,fy=ay,fz=az,wx=gx,wy=gy,wz=gz"),
                          units=parse_units("acceleration=g")) if reader == "csv" else None
    twice = [fmt.format(t=t, w=w) for t, w in ((0.0, 0), (0.1, 1), (0.1, 1), (0.2, 2), (0.3, 3))]
    path = write(tmp_path, "\n".join([header, *twice]) + "\n")
    rec = read_recording(path, reader, options) if options else read_recording(path, reader)
    assert len(rec.t) == 4 and list(np.diff(rec.t) > 0) == [True] * 3
    assert any("1 row(s) repeating the previous row's time and values dropped" in n
               for n in rec.notes)
    other = [fmt.format(t=t, w=w) for t, w in ((0.0, 0), (0.1, 1), (0.1, 2), (0.2, 2))]
    path = write(tmp_path, "\n".join([header, *other]) + "\n")
    with pytest.raises(MotionInputError) as caught:
        read_recording(path, reader, options) if options else read_recording(path, reader)
    assert caught.value.line == 4 and "again, with other values than line 3" in caught.value.reason


def test_xplane_reader_reports_bad_input_the_same_way(tmp_path):
    path = write(tmp_path, "t_s,ax,ay,az,vroll,vpitch,vyaw\n0,0,0,0,0,0,0\n1,0,0,0,x,0,0\n")
    err = error_of(path, reader=read_xplane_sp7_csv)
    assert str(err) == f"{path}:3: column 'vroll' is not a number: 'x'"
    err = error_of(write(tmp_path, "\n".join([HEADER, *good_rows(3)]), "n.csv"), reader=read_xplane_sp7_csv)
    assert err.line == 1 and "missing column(s) 't_s'" in err.reason


def test_error_is_a_value_error_and_survives_pickling():
    err = MotionInputError("a/b.csv", 12, "time does not increase (3.2 s after 3.2 s)")
    assert isinstance(err, ValueError)
    copy = pickle.loads(pickle.dumps(err))
    assert (copy.path, copy.line, copy.reason, str(copy)) == (err.path, err.line, err.reason, str(err))
    assert str(MotionInputError(Path("a/b.csv"), None, "file not found")) == "a/b.csv: file not found"


# --- the real X-Plane recording -----------------------------------------------------------


@pytest.fixture(scope="module")
def xplane_raw():
    return read_xplane_sp7_csv(XPLANE_FILE)


@pytest.fixture(scope="module")
def xplane_columns():
    """The file's columns, read independently of the package."""
    return np.loadtxt(XPLANE_FILE, delimiter=",", skiprows=1)


def xplane_kinematics(raw):
    """(K, 6) the recording's kinematic acceleration (gravity removed) and rates in V."""
    columns = np.loadtxt(XPLANE_FILE, delimiter=",", skiprows=1)
    accel, omega, _ = xplane_sp7_kinematics(columns[:, 0], columns[:, 1:4], columns[:, 4:7])
    np.testing.assert_array_equal(omega, raw.values[:, 3:])
    return np.hstack([accel, omega])


def test_xplane_rows_and_time_span(xplane_raw):
    assert xplane_raw.t.shape == (5186,) and xplane_raw.values.shape == (5186, 6)
    assert xplane_raw.t[0] == 65.902931 and xplane_raw.t[-1] == 174.055557
    assert xplane_raw.t[-1] - xplane_raw.t[0] == pytest.approx(108.152626, abs=1e-9)
    # the all-zero first row is kept: parked, level
    np.testing.assert_array_equal(xplane_raw.values[0], [0, 0, STANDARD_GRAVITY, 0, 0, 0])
    assert np.all(np.isfinite(xplane_raw.values))


def test_xplane_rates_are_converted_to_rad_s_in_vehicle_axes(xplane_raw, xplane_columns):
    p, q, r = xplane_columns[:, 4:7].T
    np.testing.assert_allclose(xplane_raw.values[:, 3:], np.c_[p, -q, -r] * DEG, rtol=1e-15, atol=0)
    assert np.max(np.abs(xplane_raw.values[:, 3])) == pytest.approx(76.18 * DEG, abs=1e-4)


def test_xplane_acceleration_is_rotated_not_scaled(xplane_raw, xplane_columns):
    """The specific force is the world-frame acceleration plus gravity's reaction turned by a
    rotation, so its magnitude is |a_W + (0, 0, g)|, sample by sample, while the components
    differ; parked (the first row) it reads (0, 0, g)."""
    raw_accel = xplane_columns[:, 1:4] @ OGL_TO_ENU.T + [0.0, 0.0, STANDARD_GRAVITY]
    np.testing.assert_allclose(
        np.linalg.norm(xplane_raw.values[:, :3], axis=1), np.linalg.norm(raw_accel, axis=1), rtol=1e-12, atol=1e-12
    )
    assert np.max(np.abs(xplane_raw.values[:, :3] - raw_accel)) > 5.0
    np.testing.assert_allclose(xplane_raw.values[0, :3], [0.0, 0.0, STANDARD_GRAVITY], atol=1e-12)


def test_xplane_gaps_found_by_resampling(xplane_raw):
    sig = resample(xplane_raw, fs=100.0, max_gap_s=0.1)
    assert sig.gaps == (Gap(65.902931, 67.240997), Gap(67.240997, 67.493904))
    assert sig.gaps[0].duration_s == pytest.approx(1.338066, abs=1e-9)
    assert resample(xplane_raw, fs=100.0, max_gap_s=0.3).gaps == (Gap(65.902931, 67.240997),)
    # By default a gap is a step longer than 3 of the file's median steps (18.9 ms here):
    # the two above and one 67.6 ms step.
    relative = resample(xplane_raw, fs=100.0)
    assert relative.median_step_s == pytest.approx(0.018928, abs=1e-6)
    assert relative.gap_threshold_s == pytest.approx(3 * relative.median_step_s)
    assert [round(g.duration_s, 6) for g in relative.gaps] == [1.338066, 0.252907, 0.067551]
    assert sig.t[0] == xplane_raw.t[0] and sig.t.shape == (10816,)


def body_velocity(t, accel, omega):
    """Integrate dv/dt = a - omega x v in the body frame alone (no world frame, no
    attitude): the vehicle starts at rest; each step turns v back by the body rotation."""
    v = np.zeros(3)
    out = np.zeros((t.shape[0], 3))
    for k in range(t.shape[0] - 1):
        dt = t[k + 1] - t[k]
        w = 0.5 * (omega[k] + omega[k + 1]) * dt
        a = 0.5 * (accel[k] + accel[k + 1]) * dt
        angle = np.linalg.norm(w)
        if angle > 0:
            x, y, z = w / angle
            axis = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
            rot = np.eye(3) + np.sin(angle) * axis + (1 - np.cos(angle)) * axis @ axis
            v = rot.T @ (v + 0.5 * a) + 0.5 * a
        else:
            v = v + a
        out[k + 1] = v
    return out


def test_xplane_axis_mapping_evidence_nose_follows_velocity(xplane_raw):
    """With the chosen mapping the aircraft flies nose first for the whole flight,
    loops included: the velocity integrated in the body frame stays within 25 deg
    of +x (forward), at light-aircraft speeds of 10..60 m/s."""
    t, values = xplane_raw.t, xplane_kinematics(xplane_raw)
    v = body_velocity(t, values[:, :3], values[:, 3:])
    airborne = t > 100.0
    speed = np.linalg.norm(v[airborne], axis=1)
    angle = np.degrees(np.arccos(np.clip(v[airborne, 0] / speed, -1.0, 1.0)))
    assert angle.max() < 25.0 and np.median(angle) < 6.0
    assert 10.0 < speed.min() and speed.max() < 60.0


def test_xplane_axis_mapping_evidence_correlations(xplane_raw):
    """Body kinematics a = omega x v + dv/dt with v along +x: a_y ~ V r, a_z ~ -V q."""
    t, (ax, ay, az, p, q, r) = xplane_raw.t, xplane_kinematics(xplane_raw).T
    flying = t > 104.0
    assert np.corrcoef(ay[flying], r[flying])[0, 1] > 0.6
    assert np.corrcoef(az[flying], -q[flying])[0, 1] > 0.8
    roll = (t >= 93.0) & (t < 102.0)  # take-off roll: forward acceleration only
    assert 2.0 < ax[roll].mean() < 2.6
    assert abs(ay[roll].mean()) < 0.2 and abs(az[roll].mean()) < 0.3
    rotation = (t >= 102.5) & (t < 105.0)  # nose up (q < 0 in V) while lifting off
    assert q[rotation].mean() < -5.0 * DEG and az[rotation].mean() > 1.5


@pytest.mark.parametrize("row, words", [
    ("0.03,0,0,0,0,0,-1e308", "an angular rate of 1e+308 rad/s is beyond any vehicle's motion"),
    ("0.03,1.7976931348623157e308,0,0,0,0,0", "an acceleration of 1.79769e+308 m/s^2"),
])
def test_native_refuses_values_beyond_any_vehicle_at_their_line(tmp_path, row, words):
    rows = good_rows(6)
    rows[3] = row
    err = error_of(write(tmp_path, "\n".join([HEADER, *rows]) + "\n"))
    assert err.line == 5 and words in str(err), str(err)
