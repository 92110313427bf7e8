# Gains for example B at 1 kHz (the paper's diverge there): R and the adaptation gains
# Y, Z, P1 scaled, each candidate on 40 plants (m, d, phi off) over the first second.
# adaptive-ros-tune config/tuning/one_link_1khz.yaml --output runs/tune_one_link
experiment: ../one_link.yaml
campaign:
  trials: 40
  seed: 2
  chunk: 20
  duration: 1.0
  grid:
    sample_period_ns: [1000000]
  draw:
    plant_simulator.parameters.m: {uniform: [0.8, 1.2]}
    plant_simulator.parameters.d: {uniform: [0.8, 1.2]}
    plant_simulator.parameters.phi: {uniform: [0.42, 0.63]}
search:
  adaptive_controller.R: [0.001, 1.0]
  adaptive_controller.Y: [0.001, 1.0]
  adaptive_controller.Z: [0.001, 1.0]
  adaptive_controller.P1: [0.1, 100.0]
cost: {percentile: 95, effort_limit: 200.0}
sampler: tpe
candidates: 40
seed: 0
