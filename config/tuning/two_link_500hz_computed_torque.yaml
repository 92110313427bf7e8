# Gains for the computed torque baseline on the two-link arm
# (two_link_500hz_computed_torque.yaml), with the budget of the paper's law's
# (tuning/two_link_500hz.yaml): the same 40 plants (seed 2, the commands a period late), cost,
# sampler, seed and number of candidates; only its poles are searched (from its 1 kHz poles,
# in the law's 500 Hz range). The gains of config/two_link_500hz_computed_torque.yaml are what
# this file gives:
#   adaptive-ros-tune config/tuning/two_link_500hz_computed_torque.yaml \
#       --output runs/tune_two_link_500hz_computed_torque \
#       --apply config/two_link_500hz_computed_torque.yaml
experiment: ../two_link_500hz_computed_torque.yaml
campaign:
  trials: 40
  seed: 2
  chunk: 40
  grid:
    sample_period_ns: [2000000]
  draw:
    plant_simulator.parameters.m1: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.l1: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.lc1: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.I1: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.m2: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.l2: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.lc2: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.I2: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.fv1: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.fv2: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.g: {scale: {uniform: [0.8, 1.2]}}
start:    # its 1 kHz gains, as the law's 500 Hz search starts from the law's
  adaptive_controller.A_c: [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -37339.252288340555, 0.0,
                            -386.4673106201513, 0.0, 0.0, -37339.252288340555, 0.0,
                            -386.4673106201513]
  adaptive_controller.K0: [-37339.252288340555, 0.0, -386.4673106201513, 0.0,
                           0.0, -37339.252288340555, 0.0, -386.4673106201513]
search:
  adaptive_controller.A_c: [0.3, 1.5]
cost: {percentile: 95, effort_limit: 80.0}
sampler: tpe
candidates: 40
seed: 0
