# Gains for example C at 1 kHz from the nominal start of flexible_joint_1khz.yaml: the
# poles of A_c (K0 follows), R and the adaptation gains, each candidate on 60 plants with
# I, J, K, beta and mgl each within +-20 % over the whole 1.5 s move, |u| <= 3 N m.
# adaptive-ros-tune config/tuning/flexible_joint_1khz.yaml --output runs/tune_flexible_joint
experiment: ../flexible_joint_1khz.yaml
campaign:
  trials: 60
  seed: 2
  chunk: 60
  grid:
    sample_period_ns: [1000000]
  draw:
    plant_simulator.parameters.I: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.J: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.K: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.beta: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.mgl: {scale: {uniform: [0.8, 1.2]}}
search:
  adaptive_controller.A_c: [0.5, 1.5]
  adaptive_controller.R: [0.001, 1000.0]
  adaptive_controller.Y: [1.0e-3, 1.0e+6]
  adaptive_controller.Z: [1.0e-3, 1.0e+6]
  adaptive_controller.P1: [1.0e-6, 1.0e+3]
  adaptive_controller.P2: [1.0e-6, 1.0e+3]
cost: {percentile: 95, effort_limit: 3.0}
sampler: tpe
candidates: 60
seed: 0
