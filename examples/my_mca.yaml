# MCA parameters written by `sp7 tune` from preset car, responsiveness 70, smoothness 50:
#   surge: {intensity: 85.0, smoothness: 40.0, truthfulness: 65.0}
#   sway:  {intensity: 85.0, smoothness: 40.0, truthfulness: 65.0}
#   heave: {intensity: 80.0, smoothness: 30.0, truthfulness: 50.0}
#   roll:  {intensity: 60.0, smoothness: 50.0, truthfulness: 50.0}
#   pitch: {intensity: 60.0, smoothness: 50.0, truthfulness: 50.0}
#   yaw:   {intensity: 80.0, smoothness: 50.0, truthfulness: 55.0}
# Units and meaning of every field: params/classical_mca.yaml.
sample_rate_hz: 125.0
scaling:
  surge:
    mode: knee
    gain: 0.32490095854249423
    knee_min: -4.5947934199881395
    knee_max: 4.5947934199881395
    knee_factor: 0.654443913303929
    hard_min: -40.0
    hard_max: 40.0
  sway:
    mode: knee
    gain: 0.32490095854249423
    knee_min: -4.5947934199881395
    knee_max: 4.5947934199881395
    knee_factor: 0.654443913303929
    hard_min: -40.0
    hard_max: 40.0
  heave:
    mode: knee
    gain: 0.2273574849765597
    knee_min: -5.278031643091577
    knee_max: 5.278031643091577
    knee_factor: 0.6118526223722295
    hard_min: -40.0
    hard_max: 40.0
  roll:
    mode: knee
    gain: 0.5743491774985175
    knee_min: -0.5
    knee_max: 0.5
    knee_factor: 0.7
    hard_min: -5.0
    hard_max: 5.0
  pitch:
    mode: knee
    gain: 0.5743491774985175
    knee_min: -0.5
    knee_max: 0.5
    knee_factor: 0.7
    hard_min: -5.0
    hard_max: 5.0
  yaw:
    mode: knee
    gain: 0.8670401643811234
    knee_min: -1.0
    knee_max: 1.0
    knee_factor: 0.7
    hard_min: -5.0
    hard_max: 5.0
translational:
  surge:
    highpass_poles_rad_s: [3.2490095854249423, 3.2490095854249423, 0.8122523963562356]
    velocity_limit_m_s: 1.1486983549970349
    sigmoid_alpha_1_m: 60.0
    return_gain_1_s: 2.2973967099940698
  sway:
    highpass_poles_rad_s: [3.2490095854249423, 3.2490095854249423, 0.8122523963562356]
    velocity_limit_m_s: 1.1486983549970349
    sigmoid_alpha_1_m: 60.0
    return_gain_1_s: 2.2973967099940698
  heave:
    highpass_poles_rad_s: [4.0, 4.0, 1.0]
    velocity_limit_m_s: 1.3195079107728942
    sigmoid_alpha_1_m: 100.0
    return_gain_1_s: 2.6390158215457884
rotational:
  roll:
    highpass_poles_rad_s: [2.0, 2.0]
    rate_limit_rad_s: 1.0
    sigmoid_alpha_1_rad: 60.0
    return_gain_1_s: 2.0
  pitch:
    highpass_poles_rad_s: [2.0, 2.0]
    rate_limit_rad_s: 1.0
    sigmoid_alpha_1_rad: 60.0
    return_gain_1_s: 2.0
  yaw:
    highpass_poles_rad_s: [0.09330329915368074, 0.09330329915368074]
    rate_limit_rad_s: 2.0
    sigmoid_alpha_1_rad: 1.0
    return_gain_1_s: 2.0
tilt:
  exact: true
  roll:
    lowpass_poles_rad_s: [2.4622888266898326, 2.4622888266898326, 2.4622888266898326]
    max_angle_deg: 3.0
    rate_limit_deg_s: 3.0
    acceleration_limit_deg_s2: 0.3
  pitch:
    lowpass_poles_rad_s: [2.4622888266898326, 2.4622888266898326, 2.4622888266898326]
    max_angle_deg: 4.0
    rate_limit_deg_s: 3.0
    acceleration_limit_deg_s2: 0.3
workspace:
  surge_mm: [-50.0, 50.0]
  sway_mm: [-55.0, 55.0]
  heave_mm: [396.0, 451.0]
  roll_deg: [-5.0, 5.0]
  pitch_deg: [-7.0, 7.0]
  yaw_deg: [-180.0, 180.0]
neutral:
  surge_mm: 0.0
  sway_mm: 0.0
  heave_mm: 423.5
envelope:
  surge:
    speed_m_s: 0.25
    acceleration_m_s2: 1.0
  sway:
    speed_m_s: 0.25
    acceleration_m_s2: 1.0
  heave:
    speed_m_s: 0.25
    acceleration_m_s2: 2.0
  roll:
    speed_deg_s: 30.0
    acceleration_deg_s2: 90.0
  pitch:
    speed_deg_s: 30.0
    acceleration_deg_s2: 90.0
  yaw:
    speed_deg_s: 180.0
    acceleration_deg_s2: 720.0
