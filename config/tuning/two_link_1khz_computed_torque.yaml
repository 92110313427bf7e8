# Gains for the computed torque baseline on the two-link arm (two_link_1khz_computed_torque.yaml),
# with the budget of the paper's law's (tuning/two_link_1khz.yaml): the same 40 plants (seed 2,
# the commands two periods late), cost, sampler, seed and number of candidates; only its poles
# are searched (the law's start, its own range). The gains of
# config/two_link_1khz_computed_torque.yaml are what this file gives:
#   adaptive-ros-tune config/tuning/two_link_1khz_computed_torque.yaml \
#       --output runs/tune_two_link_1khz_computed_torque \
#       --apply config/two_link_1khz_computed_torque.yaml
experiment: ../two_link_1khz_computed_torque.yaml
campaign:
  trials: 40
  seed: 2
  chunk: 40
  grid:
    sample_period_ns: [1000000]
    plant_simulator.input_delay: [2]   # a margin: the commands of a loaded machine land late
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
start:
  adaptive_controller.A_c: [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -34424.3, 0.0, -371.0757, 0.0,
                            0.0, -34424.3, 0.0, -371.0757]
  adaptive_controller.K0: [-34424.3, 0.0, -371.0757, 0.0, 0.0, -34424.3, 0.0, -371.0757]
search:
  adaptive_controller.A_c: [0.5, 1.5]
cost: {percentile: 95, effort_limit: 80.0}
sampler: tpe
candidates: 40
seed: 0
