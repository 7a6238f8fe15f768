# A small sweep (sp7 sweep examples/sweep.yaml --out outputs/sweep): the surge channel's
# intensity on two built-in motions, 2 x 2 = 4 cases of `sp7 mca`, each motion cut to 8 s.
design: grid
run: mca
motions: [braking, lane_change]
duration_s: 8
factors:
  - {field: abstraction.surge.intensity, values: [25, 75]}
