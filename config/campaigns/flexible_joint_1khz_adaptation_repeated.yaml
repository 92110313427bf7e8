# What adaptation buys at 1 kHz: flexible_joint_1khz.yaml repeated for 12 s, on 1000 plants
# with every physical parameter within +-20 %, the adaptive laws running and frozen at their
# (nominal) start, on the same plants. adaptive-ros-campaign
# config/campaigns/flexible_joint_1khz_adaptation_repeated.yaml --output
# runs/flexible_joint_repeated (doc/robot_rates.md)
experiment: ../flexible_joint_1khz.yaml
trials: 1000
seed: 7
chunk: 500
worst: 2
duration: 12.0                  # four out-and-back cycles of the move, 0.5 s rests
draw:
  plant_simulator.parameters.I: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.J: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.K: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.beta: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.mgl: {scale: {uniform: [0.8, 1.2]}}
grid:
  adaptive_controller.start_frozen: [false, true]
  reference_generator.parameters.cycles: [4]
