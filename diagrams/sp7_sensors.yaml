# Vive Lighthouse sensor model of SP7 (sp7_drake.systems.vive_params.ViveParams holds the same
# values; a test keeps them equal). Facts: sp7_drake/data/vive_tracking.yaml (thesis chapter 4).
# Per-axis sigma of a 3-D isotropic Gaussian: table RMSE / sqrt(3); bias = the accuracy error
# beyond the precision spread; gains = slope of e50 / 1.5382 (the median of the error norm)
# against v_avg over the velocity sweep. First version: a later step calibrates these.
tracker:                       # Vive Tracker on the platform
  rate_hz: 100.0               # the thesis resamples every device at 100 Hz, so the per-sample
                               # statistics below (noise, loss share) hold at this rate
  latency_s: 0.02              # assumption (not measured in chapter 4): 2 device periods
  position_sigma_mm: 0.309     # Table 4.3 precision RMSE 0.5352 / sqrt(3)
  orientation_sigma_deg: 0.0346  # Table 4.3 precision RMSE 0.06 / sqrt(3)
  position_bias_sigma_mm: 1.885  # sqrt(3.3091^2 - 0.5352^2) / sqrt(3), Tables 4.5 and 4.3
  orientation_bias_sigma_deg: 0.287  # sqrt(0.5^2 - 0.06^2) / sqrt(3)
  position_gain_mm_per_m_s: 26.6     # Table 4.11, fit of e50 / 1.5382 against v_avg
  orientation_gain_deg_per_m_s: 1.16 # Table 4.11, same fit
  # Table 4.11 v_avg [m/s] and loss_percent / 100 (share of samples above delta_max)
  loss_speed_m_s: [0.00999, 0.02499, 0.04998, 0.07494, 0.09984, 0.12465, 0.1346, 0.14942,
                   0.1741, 0.18394, 0.19867, 0.24759, 0.48401, 0.84472]
  loss_probability: [0.0, 0.0, 0.000079, 0.000109, 0.00141, 0.004424, 0.004921, 0.010116,
                     0.023105, 0.023936, 0.022547, 0.074551, 0.156401, 0.337519]
hmd:                           # Vive Pro HMD on the head
  rate_hz: 100.0               # as the tracker (the Vive Pro displays at 90 Hz; the tables are 100 Hz)
  latency_s: 0.02              # assumption, as the tracker
  position_sigma_mm: 0.0912    # Table 4.3 precision RMSE 0.1579 / sqrt(3)
  orientation_sigma_deg: 0.0467  # Table 4.3 precision RMSE 0.0809 / sqrt(3)
  position_bias_sigma_mm: 0.901  # sqrt(1.5688^2 - 0.1579^2) / sqrt(3), Tables 4.5 and 4.3
  orientation_bias_sigma_deg: 0.127  # sqrt(0.2345^2 - 0.0809^2) / sqrt(3)
  position_gain_mm_per_m_s: 28.7     # Table 4.13, fit of e50 / 1.5382 against v_avg
  orientation_gain_deg_per_m_s: 0.147  # Table 4.13, same fit
  loss_speed_m_s: [0.0, 0.85346]     # Table 4.13: no loss up to 853 mm/s
  loss_probability: [0.0, 0.0]
mounts:
  tracker_in_platform_xyz_m: [0.25, 0.0, 0.02]  # assumption: on the platform's front rim, inside
                                                # the 0.30 m anchor circle, clear of the seat
  tracker_in_platform_rpy_deg: [0.0, 0.0, 0.0]
  hmd_in_seat_xyz_m: [0.0, 0.0, 0.75]  # seated eye height above the seat cushion (adult
                                       # anthropometry ~0.74-0.79 m), on the yaw axis; no head motion
  hmd_in_seat_rpy_deg: [0.0, 0.0, 0.0]
