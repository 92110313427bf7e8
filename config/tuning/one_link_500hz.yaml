# Gains for example B at 500 Hz (one_link_500hz.yaml: each command a period late) from the
# 1 kHz ones: the poles of A_c (K0 follows), R, Y, Z, P1 and the normalisation mu, each
# candidate on 60 plants with every physical parameter within +-20 % over the 2 s run.
# The gains of config/one_link_500hz.yaml are what this file gives, and only this file (the
# search starts from its own start: below; the same seed gives the same study):
#   adaptive-ros-tune config/tuning/one_link_500hz.yaml --output runs/tune_one_link_500hz \
#       --apply config/one_link_500hz.yaml
experiment: ../one_link_500hz.yaml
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
start:    # the gains the search starts from: its result does not depend on the file's own
  adaptive_controller.A_c: [0.0, 1.0, -10882.64, -208.6398]
  adaptive_controller.R: [331.57, 1658.1]
  adaptive_controller.Y: [6385.3]
  adaptive_controller.Z: [1050.4]
  adaptive_controller.P1: [7843.5, 78.435, 15.685, 39.222, 15.685]
  adaptive_controller.normalisation: 0.2165
  adaptive_controller.K0: [-10882.64, -207.6398]
search:
  adaptive_controller.A_c: [0.3, 2.0]
  adaptive_controller.R: [0.01, 100.0]
  adaptive_controller.Y: [0.01, 100.0]
  adaptive_controller.Z: [0.01, 100.0]
  adaptive_controller.P1: [0.01, 100.0]
  adaptive_controller.normalisation: [0.01, 100.0]
cost: {percentile: 95, effort_limit: 50.0}
sampler: tpe
candidates: 50
seed: 0
