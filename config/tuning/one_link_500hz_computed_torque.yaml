# Gains for the computed torque baseline on the one-link robot
# (one_link_500hz_computed_torque.yaml), with the budget of the paper's law's
# (tuning/one_link_500hz.yaml): the same 60 plants (seed 2, the commands a period late), cost,
# sampler, seed and number of candidates; only its poles are searched (the law's start, its
# range). The gains of config/one_link_500hz_computed_torque.yaml are what this file gives:
#   adaptive-ros-tune config/tuning/one_link_500hz_computed_torque.yaml \
#       --output runs/tune_one_link_500hz_computed_torque \
#       --apply config/one_link_500hz_computed_torque.yaml
experiment: ../one_link_500hz_computed_torque.yaml
campaign:
  trials: 60
  seed: 2
  chunk: 60
  grid:
    sample_period_ns: [2000000]
  draw:
    plant_simulator.parameters.m: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.l: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.d: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.g: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.phi: {scale: {uniform: [0.8, 1.2]}}
start:
  adaptive_controller.A_c: [0.0, 1.0, -10882.64, -208.6398]
  adaptive_controller.K0: [-10882.64, -207.6398]
search:
  adaptive_controller.A_c: [0.3, 2.0]
cost: {percentile: 95, effort_limit: 50.0}
sampler: tpe
candidates: 50
seed: 0
