# Monte-Carlo robustness of the tuned flexible joint (flexible_joint.yaml: 1.5 s at 10 kHz):
# 10 000 plants with I, J, K, beta and mgl each within +-20 % of the values the controller's
# structure assumes. adaptive-ros-campaign config/flexible_joint_campaign.yaml --output DIR
experiment: flexible_joint.yaml
trials: 10000
seed: 1
chunk: 1000
worst: 3
draw:
  plant_simulator.parameters.I: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.J: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.K: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.beta: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.mgl: {scale: {uniform: [0.8, 1.2]}}
