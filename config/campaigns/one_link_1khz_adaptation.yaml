# What adaptation buys at 1 kHz: one_link_1khz.yaml on 1000 plants with every physical
# parameter within +-20 %, the adaptive laws running and frozen at their (nominal) start, on
# the same plants. adaptive-ros-campaign config/campaigns/one_link_1khz_adaptation.yaml
# --output runs/one_link_adaptation (doc/robot_rates.md)
experiment: ../one_link_1khz.yaml
trials: 1000
seed: 7
chunk: 500
worst: 2
draw:
  plant_simulator.parameters.m: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.l: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.d: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.g: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.phi: {scale: {uniform: [0.8, 1.2]}}
grid:
  adaptive_controller.start_frozen: [false, true]
