# A row of the Panda's comparison at 500 Hz (doc/baselines.md): PID per joint, each on the same
# 1000 arms (seed 7: every link's mass and inertia and every joint's damping within +-20 %,
# the 1 kg payload at the hand mid-move):
#   adaptive-ros-compare config/campaigns/compare_panda_500hz/*.yaml --output runs/compare_panda_500hz
experiment: ../../panda_500hz_pid.yaml
trials: 1000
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
