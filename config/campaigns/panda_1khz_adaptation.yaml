# What adaptation buys on the Panda at 1 kHz: panda_1khz.yaml on 1000 arms with every
# link's mass and inertia within +-20 %, each joint's damping within +-20 % and the 1 kg payload at the hand
# mid-move, the adaptive laws running and frozen at their (nominal) start, on the same
# arms (other seeds than its tune file's). adaptive-ros-campaign
# config/campaigns/panda_1khz_adaptation.yaml --output runs/panda_adaptation (doc/arms.md)
experiment: ../panda_1khz.yaml
trials: 1000
seed: 7
chunk: 50
worst: 2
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
  adaptive_controller.start_frozen: [false, true]
