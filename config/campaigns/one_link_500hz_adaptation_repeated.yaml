# What adaptation buys at 500 Hz: one_link_500hz.yaml repeated for 12 s, on 1000 plants with
# every physical parameter within +-20 %, the adaptive laws running and frozen at their
# (nominal) start, on the same plants. adaptive-ros-campaign
# config/campaigns/one_link_500hz_adaptation_repeated.yaml --output runs/one_link_500hz_repeated
# (doc/robot_rates.md)
experiment: ../one_link_500hz.yaml
trials: 1000
seed: 7
chunk: 500
worst: 2
duration: 12.0                  # the reference model's sin(20 t) drive: the same task, repeated
draw:
  plant_simulator.parameters.m: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.l: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.d: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.g: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.phi: {scale: {uniform: [0.8, 1.2]}}
grid:
  adaptive_controller.start_frozen: [false, true]
