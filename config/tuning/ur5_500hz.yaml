# Gains for the UR5 on a 500 Hz loop (ur5_500hz.yaml) from the description's nominal
# start: the poles (A_c, K0 and R follow) and the adaptation gains, each candidate on 40 arms
# with every link's mass and its inertia within +-20 % (drawn apart: the rotational inertia
# within 0.64-1.44 of the description's) and the 1 kg payload at the tool mid-move, the
# commands one period (2 ms) late, within the joints' effort limits.
# The gains of config/ur5_500hz.yaml are what this file gives, and only this file:
#   adaptive-ros-tune config/tuning/ur5_500hz.yaml --output runs/tune_ur5_500hz \
#       --apply config/ur5_500hz.yaml
experiment: ../ur5_500hz.yaml
campaign:
  trials: 40
  seed: 2
  chunk: 20
  draw:
    plant_simulator.parameters.mass.shoulder_link: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.mass.upper_arm_link: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.mass.forearm_link: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.mass.wrist_1_link: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.mass.wrist_2_link: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.mass.wrist_3_link: {scale: {uniform: [0.8, 1.2]}}
    plant_simulator.parameters.inertia_scale.shoulder_link: {uniform: [0.8, 1.2]}
    plant_simulator.parameters.inertia_scale.upper_arm_link: {uniform: [0.8, 1.2]}
    plant_simulator.parameters.inertia_scale.forearm_link: {uniform: [0.8, 1.2]}
    plant_simulator.parameters.inertia_scale.wrist_1_link: {uniform: [0.8, 1.2]}
    plant_simulator.parameters.inertia_scale.wrist_2_link: {uniform: [0.8, 1.2]}
    plant_simulator.parameters.inertia_scale.wrist_3_link: {uniform: [0.8, 1.2]}
start:
  adaptive_controller.parameters.poles: 200.0
  adaptive_controller.Y: [1.0]
  adaptive_controller.Z: [1.0]
  adaptive_controller.P1: [0.003]
search:
  adaptive_controller.parameters.poles: [0.5, 2.0]
  adaptive_controller.Y: [0.01, 100.0]
  adaptive_controller.Z: [0.01, 100.0]
  adaptive_controller.P1: [0.1, 10.0]
cost: {percentile: 95, saturated_samples: 0}   # within the description's effort limits
sampler: tpe
candidates: 24
seed: 0
