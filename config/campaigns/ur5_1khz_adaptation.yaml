# What adaptation buys on the UR5 at 1 kHz: ur5_1khz.yaml on 1000 arms with every
# link's mass and inertia within +-20 % and the 1 kg payload at the tool
# mid-move, the adaptive laws running and frozen at their (nominal) start, on the same
# arms (other seeds than its tune file's). adaptive-ros-campaign
# config/campaigns/ur5_1khz_adaptation.yaml --output runs/ur5_adaptation (doc/arms.md)
experiment: ../ur5_1khz.yaml
trials: 1000
seed: 7
chunk: 50
worst: 2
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
  adaptive_controller.start_frozen: [false, true]
