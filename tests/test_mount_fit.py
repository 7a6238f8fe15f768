"""--mount auto (sp7_drake.motion.mount_fit): a device's mount from its own data."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sp7_drake.frames import rpy_matrices
from sp7_drake.motion.mount_fit import fit_mount
from sp7_drake.motion.options import ReadOptions, mount_rotation
from sp7_drake.motion.readers import read_recording
from sp7_drake.units import STANDARD_GRAVITY as G

FS = 100.0


def drive(r_vd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """2.5 s standing still, then pulling away at 2 m/s^2 for 3 s, as the device (mounted
    with r_vd) reads it: f_D = R_VD^T f_V."""
    t = np.arange(0, 8, 1 / FS)
    f_v = np.tile([0.0, 0.0, G], (len(t), 1))
    f_v[(t > 2.5) & (t < 5.5), 0] = 2.0
    return t, f_v @ r_vd      # rows: (R_VD^T f_V)^T = f_V^T R_VD


@settings(max_examples=25)
@given(st.floats(-180, 180), st.floats(-80, 80), st.floats(-180, 180))
def test_the_fitted_mount_recovers_any_mount(roll, pitch, yaw):
    r_vd = rpy_matrices(np.radians([[roll, pitch, yaw]]))[0]
    t, f_d = drive(r_vd)
    fit = fit_mount(t, f_d)
    assert fit.heading_from_s == pytest.approx(2.5, abs=0.6)
    np.testing.assert_allclose(fit.r_vd, r_vd, atol=1e-6)
    np.testing.assert_allclose(mount_rotation(fit.option()), r_vd, atol=0.02)  # whole degrees


def test_a_landscape_phone_on_a_dashboard_reads_as_the_vehicle(tmp_path):
    """The case that needed --mount 180,90,0 worked out by hand."""
    r_vd = mount_rotation("180,90,0")
    t, f_d = drive(r_vd)
    path = tmp_path / "imu.csv"
    rows = ["t,ax,ay,az,gx,gy,gz"] + [f"{a:.3f},{b:.6f},{c:.6f},{d:.6f},0,0,0"
                                      for a, (b, c, d) in zip(t, f_d)]
    path.write_text("\n".join(rows) + "\n")
    from sp7_drake.motion.options import parse_columns

    columns = parse_columns("t=t,fx=ax,fy=ay,fz=az,wx=gx,wy=gy,wz=gz")
    rec = read_recording(path, "csv", ReadOptions(columns=columns, mount="auto"))
    note = next(n for n in rec.notes if n.startswith("--mount auto found"))
    found = note.split("--mount ")[2].split(" ")[0]   # at pitch 90 deg R,P,Y is not unique
    np.testing.assert_allclose(mount_rotation(found), r_vd, atol=0.02)
    moving = (rec.t > 3.0) & (rec.t < 5.0)
    np.testing.assert_allclose(rec.acceleration[moving], np.tile([2.0, 0.0, G], (moving.sum(), 1)),
                               atol=1e-3)


def test_auto_needs_gravity_in_the_data():
    t = np.arange(0, 5, 0.01)
    with pytest.raises(ValueError, match="no gravity"):
        fit_mount(t, np.zeros((len(t), 3)))


def test_a_wrong_mount_is_told_which_one_fits(tmp_path):
    from sp7_drake.motion.phone import mount_check

    up_d = mount_rotation("upright").T @ np.array([0.0, 0.0, 1.0])
    warning = mount_check(up_d, "flat", "specific force")[0]
    suggested = warning.split("--mount ")[2].split(" ")[0]
    np.testing.assert_allclose(mount_rotation(suggested) @ up_d, [0, 0, 1], atol=0.02)
