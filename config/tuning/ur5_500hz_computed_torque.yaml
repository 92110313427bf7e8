# Gains for the computed torque baseline on the UR5 (ur5_500hz_computed_torque.yaml), with the
# budget of the paper's law's (tuning/ur5_500hz.yaml): the same 40 plants (seed 2), cost, sampler, seed
# and number of candidates; only what is searched is the controller's own.
# The gains of config/ur5_500hz_computed_torque.yaml are what this file gives:
#   adaptive-ros-tune config/tuning/ur5_500hz_computed_torque.yaml \
#       --output runs/tune_ur5_500hz_computed_torque \
#       --apply config/ur5_500hz_computed_torque.yaml
experiment: ../ur5_500hz_computed_torque.yaml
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
search:
  adaptive_controller.parameters.poles: [0.5, 2.0]
cost: {percentile: 95, saturated_samples: 0}   # within the description's effort limits
sampler: tpe
candidates: 24
seed: 0
