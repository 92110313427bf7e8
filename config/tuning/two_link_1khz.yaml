# Gains for the two-link arm on a robot's 1 kHz loop (two_link_1khz.yaml) from its nominal
# start, the search's commands two periods late (a margin over the robot loop's one): the
# poles of A_c (K0 follows), R, the adaptation gains and the normalisation mu, each
# candidate on 40 arms with every physical parameter within +-20 % over the whole 4 s run
# (the payload included), within the effort limits.
# The gains of config/two_link_1khz.yaml are what this file gives, and only this file (the
# search starts from its own start: below; the same seed gives the same study):
#   adaptive-ros-tune config/tuning/two_link_1khz.yaml --output runs/tune_two_link_1khz \
#       --apply config/two_link_1khz.yaml
experiment: ../two_link_1khz.yaml
campaign:
  trials: 40
  seed: 2
  chunk: 40
  grid:
    sample_period_ns: [1000000]
    plant_simulator.input_delay: [2]   # a margin: the commands of a loaded machine land late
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
  adaptive_controller.A_c: [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -34424.3, 0.0, -371.0757, 0.0,
                            0.0, -34424.3, 0.0, -371.0757]
  adaptive_controller.R: [387980.0, 387980.0, 38.798, 38.798]
  adaptive_controller.Y: [4.2154]
  adaptive_controller.Z: [71.918]
  adaptive_controller.P1: [0.00027166]
  adaptive_controller.normalisation: 0.0047534
  adaptive_controller.K0: [-34424.3, 0.0, -371.0757, 0.0, 0.0, -34424.3, 0.0, -371.0757]
search:
  adaptive_controller.A_c: [0.5, 1.5]
  adaptive_controller.R: [0.01, 100.0]
  adaptive_controller.Y: [0.01, 100.0]
  adaptive_controller.Z: [0.01, 100.0]
  adaptive_controller.P1: [0.01, 100.0]
  adaptive_controller.normalisation: [0.01, 100.0]
cost: {percentile: 95, effort_limit: 80.0}
sampler: tpe
candidates: 40
seed: 0
