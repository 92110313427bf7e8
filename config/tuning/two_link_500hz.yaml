# Gains for the two-link arm at 500 Hz (two_link_500hz.yaml: each command a period late)
# from the 1 kHz ones: the poles of A_c (K0 follows), R, Y, Z, P1 and the normalisation mu,
# each candidate on 40 arms with every physical parameter within +-20 % over the 4 s run.
# The gains of config/two_link_500hz.yaml are what this file gives, and only this file (the
# search starts from its own start: below; the same seed gives the same study):
#   adaptive-ros-tune config/tuning/two_link_500hz.yaml --output runs/tune_two_link_500hz \
#       --apply config/two_link_500hz.yaml
experiment: ../two_link_500hz.yaml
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
start:    # the gains the search starts from: its result does not depend on the file's own
  adaptive_controller.A_c: [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -20938.51, 0.0, -289.4029,
                            0.0, 0.0, -20938.51, 0.0, -289.4029]
  adaptive_controller.R: [444.12, 444.12, 0.044412, 0.044412]
  adaptive_controller.Y: [0.52558]
  adaptive_controller.Z: [248.96]
  adaptive_controller.P1: [2.5092e-06]
  adaptive_controller.normalisation: 0.00042358
  adaptive_controller.K0: [-20938.51, 0.0, -289.4029, 0.0, 0.0, -20938.51, 0.0, -289.4029]
search:
  adaptive_controller.A_c: [0.3, 1.5]
  adaptive_controller.R: [0.01, 100.0]
  adaptive_controller.Y: [0.01, 1000.0]
  adaptive_controller.Z: [0.01, 1000.0]
  adaptive_controller.P1: [0.01, 100.0]
  adaptive_controller.normalisation: [0.01, 100.0]
cost: {percentile: 95, effort_limit: 80.0}
sampler: tpe
candidates: 40
seed: 0
