"""FlightGear's own logger CSV (header Time,<titles>), mapped by its logging XML or by its
titles; a generic-protocol log with the wrong number of fields refused at its line."""

import numpy as np
import pytest

from sp7_drake.input_errors import MotionInputError
from sp7_drake.motion.flightgear import ProtocolError
from sp7_drake.motion.options import ReadOptions
from sp7_drake.motion.readers import read_recording
from sp7_drake.units import FOOT
from sp7_drake.units import STANDARD_GRAVITY as G

LOGGING_XML = """<?xml version="1.0"?>
<PropertyList>
 <logging>
  <log>
   <enabled>true</enabled>
   <filename>sp7.csv</filename>
   <interval-ms>100</interval-ms>
   <entry><enabled>true</enabled><title>Acceleration_X</title>
     <property>/accelerations/pilot/x-accel-fps_sec</property></entry>
   <entry><enabled>true</enabled><title>Acceleration_Y</title>
     <property>/accelerations/pilot/y-accel-fps_sec</property></entry>
   <entry><enabled>true</enabled><title>Acceleration_Z</title>
     <property>/accelerations/pilot/z-accel-fps_sec</property></entry>
   <entry><enabled>true</enabled><title>P</title>
     <property>/fdm/jsbsim/velocities/p-rad_sec</property></entry>
   <entry><enabled>true</enabled><title>Q</title>
     <property>/fdm/jsbsim/velocities/q-rad_sec</property></entry>
   <entry><enabled>true</enabled><title>R</title>
     <property>/fdm/jsbsim/velocities/r-rad_sec</property></entry>
   <entry><enabled>true</enabled><title>Flaps</title>
     <property>/surface-positions/flap-pos-norm</property></entry>
  </log>
 </logging>
</PropertyList>
"""


def logging_csv(tmp_path, header="Time,Acceleration_X,Acceleration_Y,Acceleration_Z,P,Q,R,"
                                  "Flaps,Speedbrake"):
    """2 s at 10 Hz: braking at 0.1 g (x forward, FRD), yawing right 0.1 rad/s; every tick
    written twice (the logger catching up), a column of a property that does not exist."""
    rows = [header]
    for k in range(20):
        row = f"{0.1 * k:.1f},{-0.1 * G / FOOT:.4f},0,{-G / FOOT:.4f},0,0,0.1,0.5,"
        rows += [row, row]
    path = tmp_path / "fg_log.csv"
    path.write_text("\n".join(rows) + "\n")
    return path


def test_the_logger_csv_is_read_by_its_logging_xml(tmp_path):
    xml = tmp_path / "logging.xml"
    xml.write_text(LOGGING_XML)
    rec = read_recording(logging_csv(tmp_path), "flightgear", ReadOptions(protocol=xml))
    assert len(rec.t) == 20                                    # the repeats dropped
    np.testing.assert_allclose(rec.acceleration, np.tile([-0.1 * G, 0.0, G], (20, 1)),
                               atol=1e-3)                      # in V: x forward, z up
    np.testing.assert_allclose(rec.rates[:, 2], -0.1)         # yawing right
    notes = " ".join(rec.notes)
    assert "Acceleration_X (/accelerations/pilot/x-accel-fps_sec)" in notes
    assert "Flaps (not known)" in notes and "Speedbrake (not known)" in notes
    assert "repeating" in notes


def test_without_xml_titles_that_are_property_paths_or_their_last_parts_map(tmp_path):
    header = ("Time,/accelerations/pilot/x-accel-fps_sec,y-accel-fps_sec,z-accel-fps_sec,"
              "p-rad_sec,q-rad_sec,r-rad_sec,Flaps,Speedbrake")
    rec = read_recording(logging_csv(tmp_path, header), "flightgear")
    np.testing.assert_allclose(rec.acceleration[:, 0], -0.1 * G, atol=1e-3)


def test_unmapped_titles_are_refused_naming_what_is_missing(tmp_path):
    path = logging_csv(tmp_path)
    with pytest.raises(MotionInputError, match=r"fg_log.csv:1.*x-accel-fps_sec.*--protocol"):
        read_recording(path, "flightgear")


def test_a_generic_protocol_xml_for_a_logger_csv_is_refused(tmp_path):
    from sp7_drake.motion.flightgear import DEFAULT_PROTOCOL

    with pytest.raises(ProtocolError, match="generic protocol"):
        read_recording(logging_csv(tmp_path), "flightgear",
                       ReadOptions(protocol=DEFAULT_PROTOCOL))


def test_a_generic_log_with_a_field_too_many_is_refused_at_that_line(tmp_path):
    from sp7_drake.motion.flightgear import DEFAULT_PROTOCOL, read_protocol

    fields = len(read_protocol(DEFAULT_PROTOCOL).chunks)
    good = ",".join(["0"] * fields)
    path = tmp_path / "generic.csv"
    path.write_text("\n".join([good, good, good + ",0", good]) + "\n")
    with pytest.raises(MotionInputError) as caught:
        read_recording(path, "flightgear")
    assert caught.value.line == 3 and f"expected {fields} fields, found {fields + 1}" in \
        caught.value.reason
