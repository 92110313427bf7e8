# Gains for example C at 1 kHz from the nominal start of flexible_joint_1khz.yaml: the
# poles of A_c (K0 follows), R and the adaptation gains, each candidate on 60 plants with
# I, J, K, beta and mgl each within +-20 % over the whole 1.5 s move, |u| <= 3 N m.
# The gains of config/flexible_joint_1khz.yaml are what this file gives, and only this file (the
# search starts from its own start: below; the same seed gives the same study):
#   adaptive-ros-tune config/tuning/flexible_joint_1khz.yaml --output runs/tune_flexible_joint_1khz \
#       --apply config/flexible_joint_1khz.yaml
experiment: ../flexible_joint_1khz.yaml
campaign:
  trials: 60
  seed: 2
  chunk: 60
  grid:
    sample_period_ns: [1000000]
    plant_simulator.input_delay: [1]   # as a robot loop applies a command: a period late
  draw:
    plant_simulator.parameters.I: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.J: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.K: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.beta: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.mgl: {scale: {uniform: [0.8, 1.2]}}
start:    # the gains the search starts from: its result does not depend on the file's own
  adaptive_controller.A_c: [0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
                            0.0, 0.0, 0.0, 0.0, 0.0, 1.0, -75072634801.4338, -2508160540.691916,
                            -33518841.130450454, -223971.45089014876, -748.2837878942535]
  adaptive_controller.R: [1.190610728762121, 0.00011904308583111162, 5.9521542915555815e-06,
                          5.9521542915555815e-06, 5.9521542915555815e-06]
  adaptive_controller.Y: [518.732106265019]
  adaptive_controller.Z: [0.006328571653887181]
  adaptive_controller.P1: [0.8596699274736115]
  adaptive_controller.P2: [4.861811877733909e-08]
  adaptive_controller.K0: [-75072634801.4338, -2508160540.691916, -33506576.987756528,
                           -219118.05945124628, -745.5252551585838, 301948.7555278665,
                           740.9822460653842, 2044.02378232139, -740.9822460653842]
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
