# SP7 mechanism geometry (sp7_drake.mechanism.geometry.Sp7Geometry holds the same values; a test
# keeps them equal). SP7's real dimensions are not published: these were chosen by
# analyses/geometry_synthesis.py so that the prescribed box (Table 2.1) is reachable with margin
# from singularities and joint limits. urdf/*.urdf are generated from this file
# (`python -m sp7_drake.mechanism.urdf`).
base_radius_m: 0.50            # crank-axis points on the base circle
platform_radius_m: 0.30        # ball-joint anchors on the platform circle
crank_length_m: 0.25
pair_angles_deg: [0.0, 120.0, 240.0]   # base pairs; platform pairs sit 60 deg further round
base_pair_half_spacing_deg: 10.0
platform_pair_half_spacing_deg: 10.0
crank_axis_height_m: 0.0       # height of the crank axes above the floor
home_height_m: 0.401           # every crank horizontal here (the real controller's zero pose: its cranks
                               # read 0 at z = 0.401 m); sets the rod length (0.4869 m)
crank_limits_deg: [-80.0, 80.0]
seat_height_m: 0.10            # seat frame above the platform frame
mass:
  platform_and_person_kg: 150.0          # platform + seated person (a parameter, per the brief)
  platform_inertia_kg_m2: [12.0, 12.0, 8.0]  # about P's axes: a 150 kg body of ~0.6 m size
  seat_kg: 10.0
  crank_kg: 1.5
  rod_kg: 1.0
  rod_radius_m: 0.015
