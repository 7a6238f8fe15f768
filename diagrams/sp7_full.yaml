# The full SP7 digital twin for `sp7 simulate` (sp7_drake.twin.config.FullPipelineConfig):
# vehicle motion -> classical MCA -> IK -> joint drives -> closed-loop 6RSS-R plant -> Vive
# tracker and HMD -> motion compensation (by the tracker and by forward kinematics).
# File fields are relative to this folder; "" means the built-in defaults of that part.
# sp7_mca_only.yaml beside it describes the MCA alone.
pipeline: full               # full | mca (the MCA alone: source -> MCA -> loggers)
source:
  scenario: tunnel_pitch     # a built-in scenario (`sp7 scenarios`); a file below wins
  file: ""                   # a vehicle-motion CSV instead
  format: native             # native | xplane-sp7 | phyphox | sensorlog | flightgear | xplane-data
  max_gap_s: 0.0             # report input steps longer than this [s]; 0 = 3 median steps
cueing: classical            # classical | mpc | mpc-preview (model-predictive cueing, sp7_drake/mpc)
mpc_params: ""               # the MPC's parameters for mpc, mpc-preview ("": params/mpc.yaml's values)
mca_params: ../params/classical_mca.yaml
geometry: ../params/sp7_geometry.yaml
actuators: ../params/sp7_actuators.yaml
sensors: ../params/sp7_sensors.yaml    # Vive tracker and HMD model
plant:
  time_step_s: 0.002         # discrete SAP step [s]: 2 ms for interactive use, 1 ms for accuracy
  loop_model: massless_rods  # rods (rod bodies + ball constraints) | massless_rods (distance constraints)
tracking_margin:
  # The MCA commands the box of classical_mca.yaml shrunk by this much on every side, so that
  # the plant's tracking error cannot carry the true pose out of the prescribed box. The MCA's
  # motion envelope keeps every reference one the drives can follow; what is left is the
  # position loops' error in the mechanism's soft directions (surge, sway) when the load
  # changes at a corner of the box. Over hostile motions (analyses/stress_twin.py: steps of
  # 50 m/s^2 and 20 rad/s on every axis) the true pose went at most 1.9 mm (surge) and
  # 0.11 deg (roll) beyond the commanded box; on cueing motion (X-Plane, the scenarios)
  # below 0.5 mm. The controller twin (sp7 serve-twin) follows arbitrary targets, which the
  # MCA never sends: corner-to-corner jumps, switched every ~80 ms, took it up to 4.3 mm
  # (surge) and 0.51 deg (roll) beyond the commanded box (eight 60 s runs), so the margin
  # covers those with 1.7 mm and 0.29 deg to spare (analyses/stress_controller_twin.py; the
  # seat's yaw, without end stops, leads a moving reference and is not held to the box). The
  # controller's zero pose (0.401 m) lies 1 mm below the commanded heave range, 5 mm inside
  # the prescribed one.
  position_mm: 6.0
  orientation_deg: 0.8
seed: 0                      # random seed of the sensor noise: a run repeats exactly
duration_s: 0.0              # simulated time [s]; 0 = the whole input
tail_s: 0.0                  # rest appended after the input [s]
log_rate_hz: 125.0           # rate of every log [Hz]
