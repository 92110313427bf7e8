# A row of the UR5's comparison (doc/baselines.md): computed torque on the nominal model, each
# on the same 1000 plants (seed 7: every link's mass and inertia within +-20 %, the 1 kg
# payload mid-move):
#   adaptive-ros-compare config/campaigns/compare_ur5_1khz/*.yaml --output runs/compare_ur5
experiment: ../../ur5_1khz_computed_torque.yaml
trials: 1000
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
