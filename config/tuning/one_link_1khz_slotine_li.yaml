# Gains for the slotine li baseline on the one-link robot (one_link_1khz_slotine_li.yaml),
# with the budget of the paper's law's (tuning/one_link_1khz.yaml): the same 60 plants (seed
# 2, the commands three periods late), cost, sampler, seed and number of candidates; only what
# is searched is the controller's own. The gains of config/one_link_1khz_slotine_li.yaml are
# what this file gives:
#   adaptive-ros-tune config/tuning/one_link_1khz_slotine_li.yaml \
#       --output runs/tune_one_link_1khz_slotine_li \
#       --apply config/one_link_1khz_slotine_li.yaml
experiment: ../one_link_1khz_slotine_li.yaml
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
  adaptive_controller.gains.lambda_: 100.0
  adaptive_controller.gains.kd: 100.0
  adaptive_controller.gains.gamma: 1.0
search:
  adaptive_controller.gains.lambda_: [0.25, 4.0]
  adaptive_controller.gains.kd: [0.25, 4.0]
  adaptive_controller.gains.gamma: [0.001, 100.0]
cost: {percentile: 95, effort_limit: 50.0}
sampler: tpe
candidates: 50
seed: 0
