# Gains for example B at 1 kHz (the paper's diverge there), from the nominal start of
# one_link_1khz.yaml: the poles of A_c (K0 follows), R and the adaptation gains Y, Z, P1,
# each candidate on 60 plants with every physical parameter within +-20 % over the whole
# 2 s run (the mass change included).
# The gains of config/one_link_1khz.yaml are what this file gives, and only this file (the
# search starts from its own start: below; the same seed gives the same study):
#   adaptive-ros-tune config/tuning/one_link_1khz.yaml --output runs/tune_one_link_1khz \
#       --apply config/one_link_1khz.yaml
experiment: ../one_link_1khz.yaml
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
start:    # the gains the search starts from: its result does not depend on the file's own
  adaptive_controller.A_c: [0.0, 1.0, -10017.978370068826, -200.179702799732]
  adaptive_controller.R: [1.0427097094773545, 5.2142659752865095]
  adaptive_controller.Y: [26252.90106317566]
  adaptive_controller.Z: [5667.214051634101]
  adaptive_controller.P1: [1067631.891216033, 10676.318912160328, 2135.030062666038,
                           5338.743755495235, 2135.030062666038]
  adaptive_controller.K0: [-10017.978370068826, -199.179702799732]
search:
  adaptive_controller.A_c: [0.3, 2.0]
  adaptive_controller.R: [0.01, 100.0]
  adaptive_controller.Y: [0.01, 100.0]
  adaptive_controller.Z: [0.01, 100.0]
  adaptive_controller.P1: [0.01, 100.0]
cost: {percentile: 95, effort_limit: 50.0}
sampler: tpe
candidates: 50
seed: 0
