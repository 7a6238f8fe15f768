# SP7 joint drives (sp7_drake/drives/params.py, sp7_drake/drives/joint_drives.py).
# SP7's drives are unpublished ("PID + PWM per actuator", thesis section 2.4): the motor and
# gearbox values are sizing assumptions. The seat's loop is identified from the real
# controller's log (below). SI units; "output" = joint side of the gearbox. Keep equal to the
# dataclass defaults (tests/test_actuators.py checks).
crank:                              # crank_0..5, one set
  gear_ratio: 50.0                  # motor 300 rad/s (2865 rpm) at the 6 rad/s speed limit
  efficiency: 0.9                   # planetary / cycloidal stage
  torque_constant_nm_a: 0.12        # 1 kW class servo motor (peak ~9 N m)
  back_emf_v_s_rad: 0.12            # = Kt in SI units
  resistance_ohm: 0.15              # winding + bridge
  supply_v: 48.0                    # back-EMF at the speed limit: 36 V
  rotor_inertia_kg_m2: 1.5e-4       # reflected N^2 J_r = 0.375 kg m^2 on the joint
  viscous_friction_nm_s_rad: 2.0    # gearbox + bearings, at the output
  # The cranks' loop cannot be identified: in every log the cranks stand still (their
  # references are 0 or -7/65536 rad). They keep the sized PID.
  law: pid
  kp: 60000.0                       # holds the loaded legs in their soft surge+pitch, sway+roll
                                    # directions: at 20000 a 40 mm surge move overshot 2-3 mm,
                                    # at 2000 the platform topples (measured)
  ki: 300000.0                      # ki/kp = 5 /s: takes up the 68..159 N m gravity load in 0.2 s
  kd: 400.0                         # the lightest crank modes (~0.4 kg m^2) at 2 ms allow no more
  position_gain_1_s: 10.0           # servo law only (unused here)
  velocity_feedforward: 1.0
  velocity_gain_nm_s_rad: 150.0
  velocity_integral_gain_nm_rad: 0.0
  delay_s: 0.0                      # transport delay of the reference [s]
  controller_rate_hz: 500.0         # 2 ms; ~1 ms electrical time constant is neglected
  torque_limit_nm: 400.0            # URDF effort limit; 2.5x the 159 N m static peak in the box
  speed_limit_rad_s: 6.0            # URDF velocity limit
seat:                               # seat_yaw
  gear_ratio: 50.0
  efficiency: 0.9
  torque_constant_nm_a: 0.10
  back_emf_v_s_rad: 0.10
  resistance_ohm: 0.30
  supply_v: 48.0                    # back-EMF at the speed limit: 30 V
  rotor_inertia_kg_m2: 5.0e-5       # reflected 0.125 kg m^2 (seat: 0.34 kg m^2)
  viscous_friction_nm_s_rad: 0.5
  # Identified on the real SP7 (analyses/identify_drives.py, the 126 s yaw session
  # data/sp7_controller_logs/SP7MotionData-20220601183017.log: a 0-300 deg ramp at 5 deg/s
  # by JOINT_TARGETS). The real seat leads its reference on the ramp (+0.39 deg), starts at
  # ~1.9x the commanded rate and, when the rate target is held 0.5 s after the position
  # stops, overshoots by ~1 deg: a position loop whose velocity feed-forward exceeds one.
  # The twin's own seat axis (this law, the twin's command chain, the seat's inertia),
  # fitted by least squares: residual RMS 0.0085 deg over the session (0.41 deg for the
  # best PID of the former kind, which has no such feed-forward).
  law: servo
  position_gain_1_s: 8.39           # 95 % CI 8.31..8.48 (time constant 0.119 s)
  velocity_feedforward: 1.780       # 95 % CI 1.772..1.787
  delay_s: 0.0                      # best of 0..12 ms: the twin's command chain (follower,
                                    # IK, drive sampling) already delays the reference ~6-8 ms
                                    # and the profile is flat (0.0085..0.0092 deg)
  velocity_gain_nm_s_rad: 46.0      # not identifiable: any velocity loop faster than ~50 rad/s
                                    # fits the log equally (0.0089 deg at 50, 0.0085 at 100);
                                    # 100 rad/s on 0.46 kg m^2, 0.2 of the 2 ms step's limit
  velocity_integral_gain_nm_rad: 0.0  # the data need none (no load on the vertical axis)
  kp: 1500.0                        # law pid (the former sizing, a documented alternative):
  ki: 300.0                         # ~9 Hz on 0.46 kg m^2, lag J a / kp < 0.3 deg
  kd: 42.0                          # damping ratio ~0.8
  controller_rate_hz: 500.0         # must equal crank's
  torque_limit_nm: 100.0            # URDF effort limit
  speed_limit_rad_s: 6.0            # URDF velocity limit
