"""The controller twin behaves as the real controller where the logs show it: the seat turns
without end stops on JOINT_TARGETS and follows their rates, home has the cranks at 0,
MOTION_DATA's seat rate is in the real controller's unit. Driven through TwinController (the
path `sp7 serve-twin` and `sp7 replay` share) on a virtual clock."""

import math
import pathlib

import numpy as np
import pytest

from sp7_drake.live.controller import TwinController
from sp7_drake.live.protocol import (SEAT_RATE_SCALE, Command, EeTargets, JointTargets,
                                     MotionData, ZERO_POSE, decode_frame, encode_frame)
from sp7_drake.live.session import home_pose, nearest_turn
from sp7_drake.twin.pipeline import load_pipeline_parts

REPO = pathlib.Path(__file__).resolve().parents[1]
CLIENT = ("127.0.0.1", 40000)
TARGET_PERIOD = 1.0 / 60.0


@pytest.fixture(scope="module")
def parts():
    return load_pipeline_parts(REPO / "diagrams" / "sp7_full.yaml")


class Client:
    """A client on a virtual clock: datagrams at the times it is told."""

    def __init__(self, parts):
        self.controller = TwinController(parts, 250.0)
        self.packet = 0
        self.send(Command.CONNECT, b"", 0.0)

    def send(self, command, payload, t):
        self.packet += 1
        return self.controller.handle(encode_frame(self.packet, command, payload), CLIENT, t)

    def joints(self, t, positions, rates):
        self.send(Command.JOINT_TARGETS, JointTargets(tuple(positions), tuple(rates)).payload(), t)

    def run_to(self, t):
        self.controller.advance_to(t)
        return self.controller.twin.joints()


def seat_ramp(client, speed, end_deg, t0=0.1, hold_s=0.0, until=None):
    """A yaw feeder as the lab's GUI sends it: JOINT_TARGETS at 60 Hz, cranks at 0."""
    t, seat = t0, 0.0
    end = math.radians(end_deg)
    duration = end / speed
    samples = []
    while t < (until or t0 + duration + hold_s + 1.5):
        seat = min((t - t0) * speed, end)
        rate = speed if t < t0 + duration + hold_s else 0.0
        q, _, ref = client.run_to(t)
        samples.append((t, q[6], ref[6], ref[13]))
        client.joints(t, [0.0] * 6 + [seat], [0.0] * 6 + [rate])
        t += TARGET_PERIOD
    return np.array(samples)


def test_joint_targets_turn_the_seat_beyond_half_a_turn(parts):
    client = Client(parts)
    samples = seat_ramp(client, math.radians(90.0), 400.0)
    final = math.degrees(samples[-1, 1])
    assert final == pytest.approx(400.0, abs=0.05)            # no clamp at +-179.2 deg
    assert np.abs(np.diff(samples[:, 1])).max() < math.radians(3.0)   # continuous, no wrap
    events = [e.kind for e in client.controller.session.events]
    assert "clamped" not in events and "rejected" not in events


def test_the_rate_a_joint_target_carries_is_the_reference_rate_and_is_fed_forward(parts):
    """Same positions, different rates: the reference rate is what was sent (jvelref) and
    the seat runs ahead of its held position by (kff - 1) v / kpos only when it is sent."""
    leads = {}
    for label, send_rate in (("with", True), ("without", False)):
        client = Client(parts)
        t, speed = 0.1, math.radians(10.0)
        rows = []
        while t < 3.0:
            q, _, ref = client.run_to(t)
            rows.append((t, q[6], ref[6], ref[13]))
            seat = (t - 0.1) * speed
            client.joints(t, [0.0] * 6 + [seat], [0.0] * 6 + [speed if send_rate else 0.0])
            t += TARGET_PERIOD
        rows = np.array(rows)
        steady = rows[:, 0] > 2.0
        if send_rate:
            np.testing.assert_allclose(rows[steady, 3], speed, atol=2.0 / 65536)
        else:
            assert np.all(rows[steady, 3] == 0.0)
        leads[label] = float(np.mean(rows[steady, 1] - rows[steady, 2]))
    seat = parts.actuators.seat
    expected = (seat.velocity_feedforward - 1.0) * math.radians(10.0) / seat.position_gain_1_s
    assert leads["with"] > 0.6 * expected
    assert leads["without"] < 0.0          # without its rate the position loop lags


def test_home_is_the_zero_pose_with_the_cranks_at_zero(parts):
    client = Client(parts)
    q, _, ref = client.run_to(0.5)
    np.testing.assert_allclose(ref[:7], 0.0, atol=1e-9)
    np.testing.assert_allclose(q[:6], 0.0, atol=math.radians(0.005))
    status = client.controller.status()
    assert status.platform_pose[2] == pytest.approx(0.401, abs=2e-5)


def test_reset_takes_the_seat_home_on_its_nearest_turn(parts):
    client = Client(parts)
    seat_ramp(client, math.radians(90.0), 300.0)
    t = client.controller.time()
    handled = client.send(Command.RESET, b"", t)
    assert handled.homed
    q, _, ref = client.run_to(t + 3.0)
    assert math.degrees(ref[6]) == pytest.approx(360.0, abs=1e-6)
    assert math.degrees(q[6]) == pytest.approx(360.0, abs=0.05)
    np.testing.assert_allclose(q[:6], 0.0, atol=math.radians(0.005))
    assert nearest_turn(math.radians(300.0)) == pytest.approx(2 * math.pi)
    assert home_pose(math.radians(-200.0))[5] == pytest.approx(-2 * math.pi)


def test_an_ee_yaw_is_taken_on_the_seats_turn_and_kept_in_the_box(parts):
    client = Client(parts)
    seat_ramp(client, math.radians(90.0), 350.0)
    t = client.controller.time() + 0.1
    pose = list(ZERO_POSE)
    pose[5] = math.radians(-5.0)          # = 355 deg on the seat's turn
    client.send(Command.EE_TARGETS, EeTargets(tuple(pose), (0.0,) * 6).payload(), t)
    _, _, ref = client.run_to(t + 1.0)
    assert math.degrees(ref[6]) == pytest.approx(355.0, abs=1e-3)
    # beyond the MCA's yaw limit: clamped to it, on the turn nearest the seat (355 deg is
    # nearer 179.2 deg than 539.2 deg)
    pose[5] = math.radians(179.9)
    client.send(Command.EE_TARGETS, EeTargets(tuple(pose), (0.0,) * 6).payload(), t + 1.0)
    _, _, ref = client.run_to(t + 3.5)
    upper = math.degrees(client.controller.session.limits.upper[5])
    assert 170.0 < upper < 179.9
    assert math.degrees(ref[6]) == pytest.approx(upper, abs=1e-3)
    assert "clamped" in [e.kind for e in client.controller.session.events]


def test_motion_data_reports_the_seat_rate_in_the_real_controllers_unit(parts):
    client = Client(parts)
    samples = seat_ramp(client, math.radians(10.0), 20.0, until=1.5)
    assert samples.size
    status = client.controller.status()
    frame = decode_frame(client.controller.motion_data(status, 1234))
    data = MotionData.from_payload(frame.payload)
    assert frame.packet_id == 1234
    assert data.jvel[6] == pytest.approx(SEAT_RATE_SCALE * status.joint_velocities[6],
                                         abs=2.0 / 65536 * SEAT_RATE_SCALE)
    assert data.jvel[6] > 100.0              # ~10 deg/s = 0.17 rad/s -> ~110
    assert data.jvelref[6] == pytest.approx(math.radians(10.0), abs=2.0 / 65536)
    assert data.jvel[0] == pytest.approx(status.joint_velocities[0], abs=2.0 / 65536)


@pytest.mark.parametrize("turn", [0, 1, -2])
def test_an_ee_goal_carried_by_its_twist_keeps_its_yaw_inside_the_box_on_its_turn(turn):
    from sp7_drake.live.follower import EXTRAPOLATION_S, goal_pose, goal_vector

    lower, upper = math.radians(-179.2), math.radians(179.2)
    offset = 2.0 * math.pi * turn
    for yaw, rate in ((math.radians(178.0), 3.0), (math.radians(-178.0), -3.0)):
        goal = goal_vector([0, 0, 0.42, 0, 0, yaw + offset], [0, 0, 0, 0, 0, rate], 1.0)
        ahead = goal_pose(goal, 1.0 + EXTRAPOLATION_S, (lower, upper))
        assert lower + offset - 1e-12 <= ahead[5] <= upper + offset + 1e-12
        assert abs(ahead[5] - (yaw + offset)) > math.radians(1.0)  # it did move toward the limit
    joint = goal_vector([0, 0, 0.42, 0, 0, math.radians(178.0)], [0, 0, 0, 0, 0, 3.0], 1.0,
                        joint_target=True)
    assert goal_pose(joint, 1.0 + EXTRAPOLATION_S, (lower, upper))[5] > upper  # no end stop
