# Gains for the computed torque baseline on the one-link robot
# (one_link_1khz_computed_torque.yaml), with the budget of the paper's law's
# (tuning/one_link_1khz.yaml): the same 60 plants (seed 2, the commands three periods late),
# cost, sampler, seed and number of candidates; only its poles are searched (the law's start,
# its range). The gains of config/one_link_1khz_computed_torque.yaml are what this file gives:
#   adaptive-ros-tune config/tuning/one_link_1khz_computed_torque.yaml \
#       --output runs/tune_one_link_1khz_computed_torque \
#       --apply config/one_link_1khz_computed_torque.yaml
experiment: ../one_link_1khz_computed_torque.yaml
campaign:
  trials: 60
  seed: 2
  chunk: 60
  grid:
    sample_period_ns: [1000000]
    plant_simulator.input_delay: [3]   # a margin: the commands of a loaded machine land late
  draw:
    plant_simulator.parameters.m: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.l: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.d: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.g: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.phi: {scale: {uniform: [0.8, 1.2]}}
start:
  adaptive_controller.A_c: [0.0, 1.0, -10017.978370068826, -200.179702799732]
  adaptive_controller.K0: [-10017.978370068826, -199.179702799732]
search:
  adaptive_controller.A_c: [0.3, 2.0]
cost: {percentile: 95, effort_limit: 50.0}
sampler: tpe
candidates: 50
seed: 0
