# Why R weighs each joint by its inertia: panda_1khz.yaml with R = I instead, on
# 200 plants drawn as panda_1khz_adaptation.yaml draws them (seed 7). adaptive-ros-campaign
# config/campaigns/panda_1khz_uniform_r.yaml --output runs/panda_uniform_r (doc/arms.md)
experiment: ../panda_1khz.yaml
trials: 200
seed: 7
chunk: 50
worst: 1
draw:
  plant_simulator.parameters.mass.panda_link1: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.mass.panda_link2: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.mass.panda_link3: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.mass.panda_link4: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.mass.panda_link5: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.mass.panda_link6: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.mass.panda_link7: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.mass.panda_hand: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.inertia_scale.panda_link1: {uniform: [0.8, 1.2]}
  plant_simulator.parameters.inertia_scale.panda_link2: {uniform: [0.8, 1.2]}
  plant_simulator.parameters.inertia_scale.panda_link3: {uniform: [0.8, 1.2]}
  plant_simulator.parameters.inertia_scale.panda_link4: {uniform: [0.8, 1.2]}
  plant_simulator.parameters.inertia_scale.panda_link5: {uniform: [0.8, 1.2]}
  plant_simulator.parameters.inertia_scale.panda_link6: {uniform: [0.8, 1.2]}
  plant_simulator.parameters.inertia_scale.panda_link7: {uniform: [0.8, 1.2]}
  plant_simulator.parameters.inertia_scale.panda_hand: {uniform: [0.8, 1.2]}
  plant_simulator.parameters.damping.panda_joint1: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.damping.panda_joint2: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.damping.panda_joint3: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.damping.panda_joint4: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.damping.panda_joint5: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.damping.panda_joint6: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.damping.panda_joint7: {scale: {uniform: [0.8, 1.2]}}
grid:
  adaptive_controller.R: [[1.0]]     # every joint weighed alike
