# Gains for the pid baseline on the two-link arm (two_link_500hz_pid.yaml), with
# the budget of the paper's law's (tuning/two_link_500hz.yaml): the same 40 plants (seed 2, the
# commands a period late), cost, sampler, seed and number of candidates; only what is
# searched is the controller's own. The gains of config/two_link_500hz_pid.yaml are what
# this file gives:
#   adaptive-ros-tune config/tuning/two_link_500hz_pid.yaml \
#       --output runs/tune_two_link_500hz_pid \
#       --apply config/two_link_500hz_pid.yaml
experiment: ../two_link_500hz_pid.yaml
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
  adaptive_controller.gains.kp: [12879.506748910793]
  adaptive_controller.gains.kd: [58.94716875270499]
  adaptive_controller.gains.ki: [35829.41624479774]
search:
  adaptive_controller.gains.kp: [0.1, 4.0]
  adaptive_controller.gains.kd: [0.25, 4.0]
  adaptive_controller.gains.ki: [0.01, 10.0]
cost: {percentile: 95, effort_limit: 80.0}
sampler: tpe
candidates: 40
seed: 0
