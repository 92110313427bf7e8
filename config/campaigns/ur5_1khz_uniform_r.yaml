# Why R weighs each joint by its inertia: ur5_1khz.yaml with R = I instead, on
# 200 plants drawn as ur5_1khz_adaptation.yaml draws them (seed 7). adaptive-ros-campaign
# config/campaigns/ur5_1khz_uniform_r.yaml --output runs/ur5_uniform_r (doc/arms.md)
experiment: ../ur5_1khz.yaml
trials: 200
seed: 7
chunk: 50
worst: 1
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
grid:
  adaptive_controller.R: [[1.0]]     # every joint weighed alike
