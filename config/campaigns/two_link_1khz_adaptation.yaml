# What adaptation buys at 1 kHz: two_link_1khz.yaml on 1000 arms with every physical
# parameter within +-20 %, the adaptive laws running and frozen at their (nominal) start,
# on the same arms. adaptive-ros-campaign config/campaigns/two_link_1khz_adaptation.yaml
# --output runs/two_link_adaptation (doc/robot_rates.md)
experiment: ../two_link_1khz.yaml
trials: 1000
seed: 7
chunk: 500
worst: 2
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
grid:
  adaptive_controller.start_frozen: [false, true]
