# The classical MCA alone (sp7_drake.twin.config.FullPipelineConfig with pipeline: mca):
# vehicle motion -> input scaling -> translational, rotational and tilt channels -> platform
# reference, logged at the MCA rate. `sp7 simulate diagrams/sp7_mca_only.yaml` writes the
# files of `sp7 mca`; `sp7 diagram diagrams/sp7_mca_only.yaml --out mca.svg` draws it.
pipeline: mca
source:
  scenario: tunnel_pitch     # a built-in scenario (`sp7 scenarios`); a file below wins
  file: ""                   # a vehicle-motion CSV instead
  format: native             # native | xplane-sp7 | phyphox | sensorlog | flightgear | xplane-data
  max_gap_s: 0.0             # report input steps longer than this [s]; 0 = 3 median steps
cueing: classical            # classical | mpc | mpc-preview (model-predictive cueing, sp7_drake/mpc)
mpc_params: ""               # the MPC's parameters for mpc, mpc-preview ("": params/mpc.yaml's values)
mca_params: ../params/classical_mca.yaml
duration_s: 0.0              # simulated time [s]; 0 = the whole input
tail_s: 0.0                  # rest appended after the input [s]
