# Model-predictive cueing (sp7_drake/mpc/, `--cueing mpc|mpc-preview`). The field defaults of
# sp7_drake/mpc/params.py are these values (a test keeps the two equal).
#
# What the MPC shares with the classical MCA is taken from the classical parameter set
# (params/classical_mca.yaml): sample rate, neutral pose, the box, the motion envelope, and the
# tilt's rate and acceleration limits (the perception thresholds, 3 deg/s and 0.3 deg/s^2).
# The perceived signals are the cueing judge's (params/perception.yaml: its vestibular models,
# discretised exactly as the judge does, and its thresholds).
#
# Weights are dimensionless: each perceived error is divided by its channel's threshold, each
# washout term by its limit. Measured on the built-in scenarios and the X-Plane recording
# (analyses/mpc_cueing.py); the README gives the table.

# Move blocking [MCA samples per held input]: 8 ms steps at first, 256 ms at the end. 252
# samples = 2.0 s: a longer horizon with a predicted (not known) future made the rotational
# channels worse than classical (the plan commits to tilts the prediction does not deliver).
horizon_blocks: [1, 1, 1, 1, 2, 2, 2, 2, 4, 4, 4, 4, 8, 8, 8, 8, 16, 16, 16, 16, 32, 32, 32, 32]
# mpc-preview knows the recording's future: 764 samples = 6.1 s lets it start a tilt early
# (at 0.3 deg/s^2 a tilt needs 10 s to reach its 3 deg/s rate limit).
preview_horizon_blocks: [1, 1, 1, 1, 2, 2, 2, 2, 4, 4, 4, 4, 8, 8, 8, 8, 16, 16, 16, 16, 32, 32, 32, 32, 64, 64, 64, 64, 128, 128]

perceived:   # weight of each perceived error / threshold
  fx: 1.0
  fy: 1.0
  fz: 1.0
  wx: 1.0    # with rotation unweighted, its error grows several-fold: keep it
  wy: 1.0
  wz: 1.0

washout:     # pull toward neutral (each term normalised by its limit)
  position: 0.05      # translation / half the box
  velocity: 0.05      # translation rate and onset rate / the envelope's speed
  tilt: 0.002         # tilt / its angle budget (tilt_coordination.max_angle_deg): kept small,
                      # tilt is the only way to sustain a specific force
  onset: 0.05         # the onset rotation / half the box
  yaw: 5.0            # seat yaw / half its range: the canal punishes any return, so a
                      # small weight left the seat turned (57 deg still 0.998 rad after 30 s)
  acceleration: 0.001 # input effort / the envelope's acceleration (keeps the QP strictly convex)
  terminal: 10.0      # the state weights again at the horizon's end, x this: a cost-to-go that
                      # makes a 2 s horizon wash out (yaw back from 57 deg to 7 deg in 30 s)

# Per input axis, factors on the washout and effort weights above (1 = as they are): what the
# tuning abstraction layer's truthfulness and smoothness move for the MPC (sp7_drake/mpc/tuning.py;
# `sp7 tune --cueing mpc`, `sp7 autotune --cueing mpc`). washout: the axis's washout terms
# (surge and sway: also the tilt that sustains their force); effort: its input effort.
axes:
  surge: {washout: 1.0, effort: 1.0}
  sway:  {washout: 1.0, effort: 1.0}
  heave: {washout: 1.0, effort: 1.0}
  roll:  {washout: 1.0, effort: 1.0}
  pitch: {washout: 1.0, effort: 1.0}
  yaw:   {washout: 1.0, effort: 1.0}

# The vehicle's motion over the horizon when its future is unknown: "decay" (from its present
# value toward rest with decay_time_s) measured better than "hold" (held): the same
# specific-force error (31 % vs 32 % below classical) with the rotational channels better
# than classical instead of equal.
prediction: decay
decay_time_s: 1.0

solver:
  # DAQP (dual active set) on one persistent workspace, warm-started from the last active
  # set: a median of 1-3 iterations per sample. Past either cap the previous plan is used.
  max_iterations: 200
  time_limit_s: 0.004
  # Every hard limit is tightened by 2 % inside the QP; the applied input is then projected
  # onto the exact tilt limits, and the motion envelope holds the exact box.
  constraint_margin: 0.02
