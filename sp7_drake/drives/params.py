"""Typed parameters of SP7's joint drives: position loop (PID or servo cascade), PWM, DC
motor, gearbox.

SP7's drives are not published beyond "PID + PWM per actuator" (thesis section 2.4) and
servo motors sized for a 150 kg payload on 0.25 m cranks. The seat's loop is identified from
the real controller's log (SEAT_IDENTIFIED); every other default below is a sizing
assumption, with its reasoning (the logs never move the cranks). The field defaults equal params/sp7_actuators.yaml
(a test keeps the two equal). SI units throughout; "output" means the joint side of the
gearbox, "motor" the rotor side.

Crank sizing: holding_torques of the plant (massless_rods, default geometry) at the 32
corners of the prescribed box (surge +-50 mm, sway +-55 mm, heave 396..451 mm, roll +-5 deg,
pitch +-7 deg, yaw 0) peaks at 159 N m on a crank (68 N m at the neutral pose). The output
torque limit is 400 N m (the URDF's effort limit): 2.5x the static peak, the rest for
accelerating 160 kg at the cueing accelerations. A 1 kW class motor (Kt = Ke = 0.12, peak
~9 N m) behind a 50:1 gearbox (90 %) gives 50 * 0.9 * 0.12 * i: the 400 N m limit needs
i = 74 A; at the 6 rad/s speed limit the motor turns 300 rad/s (2865 rpm, a 3000 rpm class
motor) and its back-EMF is 36 V of the 48 V supply.

Crank gains: the position loop must hold the platform against the change of load across
the box. The legs are loaded (negative geometric stiffness) and the box's surge and sway,
coupled with pitch and roll, are the mechanism's softest directions: a small crank error
moves the platform far there. With kp = 20000 and ki/kp = 1 /s the load change of a 40 mm
surge move left the platform 2-3 mm beyond its reference for about a second (measured);
kp = 60000 with ki/kp = 5 /s brings that below 0.6 mm. kd stays 400: the loop is discrete
at 2 ms and the lightest crank modes (~0.4 kg m^2) allow no more damping gain.

Seat sizing: the yaw axis is vertical (holding torque 0); the load is the seat's 0.34 kg m^2
plus friction. 100 N m limit (URDF), a 0.1 N m/A motor behind 50:1. Its law is the servo
cascade with the identified feed-forward 1.78 and position gain 8.39 /s; the velocity loop
(46 N m s/rad, ~100 rad/s bandwidth on the seat's inertia) is fast enough not to matter,
which is all the data say about it. The PID gains stay for law: pid.
"""


import dataclasses

JOINT_KINDS = ("crank", "seat")


LAWS = ("pid", "servo")
"""The drive laws (sp7_drake.drives.joint_drives): "pid", a PID position loop straight to the
current; "servo", the cascade of an industrial servo (a position loop with velocity
feed-forward commands a velocity loop), the form identified on the real seat axis."""


@dataclasses.dataclass
class DriveParams:
    """One drive (motor + gearbox + position loop) of a joint kind.

    gear_ratio N: motor angle / joint angle [-]; efficiency: gearbox torque efficiency in
    (0, 1] (applied in both directions of power flow, a simplification); torque_constant_nm_a
    Kt [N m/A]; back_emf_v_s_rad Ke [V s/rad] (= Kt in SI for a DC motor); resistance_ohm R
    (winding + drive); supply_v: the PWM bridge's supply [V]; rotor_inertia_kg_m2 J_r (motor
    side, reflected as N^2 J_r on the joint through Drake's JointActuator); viscous_friction
    [N m s/rad] at the output; controller_rate_hz; torque_limit_nm (output, the drive's
    current limit); speed_limit_rad_s (output).

    law: "pid" or "servo" (LAWS). pid: kp [N m/rad], ki [N m/(rad s)], kd [N m s/rad] on the
    output side, the reference extrapolated along its rate between commands. servo: the
    reference held as it arrives (the real controller reports the last target as its
    reference), v_cmd = velocity_feedforward * rate + position_gain_1_s * (q_ref - q) [rad/s],
    and a velocity loop velocity_gain_nm_s_rad [N m s/rad] + velocity_integral_gain_nm_rad
    [N m/rad] on v_cmd - v. delay_s: transport delay of the reference [s] (either law; whole
    controller periods).
    """

    gear_ratio: float = 50.0
    efficiency: float = 0.9
    torque_constant_nm_a: float = 0.12
    back_emf_v_s_rad: float = 0.12
    resistance_ohm: float = 0.15
    supply_v: float = 48.0
    rotor_inertia_kg_m2: float = 1.5e-4
    viscous_friction_nm_s_rad: float = 2.0
    law: str = "pid"
    kp: float = 60000.0
    ki: float = 300000.0
    kd: float = 400.0
    position_gain_1_s: float = 10.0
    velocity_feedforward: float = 1.0
    velocity_gain_nm_s_rad: float = 150.0
    velocity_integral_gain_nm_rad: float = 0.0
    delay_s: float = 0.0
    controller_rate_hz: float = 500.0
    torque_limit_nm: float = 400.0
    speed_limit_rad_s: float = 6.0


SEAT_IDENTIFIED = {"position_gain_1_s": 8.39, "velocity_feedforward": 1.780, "delay_s": 0.0}
"""The seat's servo loop as identified on the real SP7 (analyses/identify_drives.py on
data/sp7_controller_logs/SP7MotionData-20220601183017.log); params/sp7_actuators.yaml gives
the fit's residual and confidence."""


def _seat_defaults() -> DriveParams:
    return DriveParams(torque_constant_nm_a=0.10, back_emf_v_s_rad=0.10, resistance_ohm=0.30,
                       rotor_inertia_kg_m2=5.0e-5, viscous_friction_nm_s_rad=0.5, law="servo",
                       kp=1500.0, ki=300.0, kd=42.0, velocity_gain_nm_s_rad=46.0,
                       velocity_integral_gain_nm_rad=0.0, torque_limit_nm=100.0,
                       **SEAT_IDENTIFIED)


@dataclasses.dataclass
class ActuatorParams:
    """The six crank drives (one parameter set) and the seat-yaw drive.

    Both kinds must share controller_rate_hz (one discrete JointDrives system).
    """

    crank: DriveParams = dataclasses.field(default_factory=DriveParams)
    seat: DriveParams = dataclasses.field(default_factory=_seat_defaults)


_POSITIVE = ("gear_ratio", "torque_constant_nm_a", "back_emf_v_s_rad", "resistance_ohm",
             "supply_v", "kp", "position_gain_1_s", "velocity_gain_nm_s_rad",
             "controller_rate_hz", "torque_limit_nm", "speed_limit_rad_s")
_NON_NEGATIVE = ("rotor_inertia_kg_m2", "viscous_friction_nm_s_rad", "ki", "kd",
                 "velocity_feedforward", "velocity_integral_gain_nm_rad", "delay_s")
MAX_DELAY_S = 0.1
"""Longest reference delay a drive models [s] (the delay line is part of its state)."""


def problems_of(params: ActuatorParams) -> list:
    """Every reason why params cannot run, as config.Problem with dotted field names."""
    from sp7_drake.config import Problem, is_finite_number

    problems = []
    for kind in JOINT_KINDS:
        drive = getattr(params, kind)
        for name in _POSITIVE:
            value = getattr(drive, name)
            if not (is_finite_number(value) and value > 0.0):
                problems.append(Problem(f"{kind}.{name}", f"must be finite and > 0, got {value!r}"))
        for name in _NON_NEGATIVE:
            value = getattr(drive, name)
            if not (is_finite_number(value) and value >= 0.0):
                problems.append(Problem(f"{kind}.{name}", f"must be finite and >= 0, got {value!r}"))
        if drive.law not in LAWS:
            problems.append(Problem(f"{kind}.law", f"must be one of {LAWS}, got {drive.law!r}"))
        if is_finite_number(drive.delay_s) and drive.delay_s > MAX_DELAY_S:
            problems.append(Problem(f"{kind}.delay_s", f"must be <= {MAX_DELAY_S:g} s, got "
                                    f"{drive.delay_s!r}"))
        if not (is_finite_number(drive.efficiency) and 0.0 < drive.efficiency <= 1.0):
            problems.append(Problem(f"{kind}.efficiency", f"must lie in (0, 1], got "
                                    f"{drive.efficiency!r}"))
        if (is_finite_number(drive.back_emf_v_s_rad) and is_finite_number(drive.gear_ratio)
                and is_finite_number(drive.speed_limit_rad_s) and drive.back_emf_v_s_rad > 0.0
                and drive.gear_ratio * drive.back_emf_v_s_rad * drive.speed_limit_rad_s
                > drive.supply_v * 1.0000001 and drive.supply_v > 0.0):
            problems.append(Problem(f"{kind}.speed_limit_rad_s", "the back-EMF at the speed "
                                    "limit (gear_ratio * back_emf_v_s_rad * speed_limit_rad_s = "
                                    f"{drive.gear_ratio * drive.back_emf_v_s_rad * drive.speed_limit_rad_s:g}"
                                    f" V) exceeds supply_v ({drive.supply_v:g} V)"))
    if params.crank.controller_rate_hz != params.seat.controller_rate_hz:
        problems.append(Problem("seat.controller_rate_hz", "must equal crank.controller_rate_hz "
                                f"({params.seat.controller_rate_hz!r} != "
                                f"{params.crank.controller_rate_hz!r})"))
    return problems


def load_actuator_params(path) -> ActuatorParams:
    """params/sp7_actuators.yaml-style file -> ActuatorParams (missing fields: defaults)."""
    from sp7_drake.config import load_typed

    return load_typed(path, ActuatorParams, defaults=ActuatorParams(), validate=problems_of)
