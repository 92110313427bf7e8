# Gains for the Panda on a 500 Hz loop (panda_500hz.yaml) from the description's
# nominal start: the poles (A_c, K0 and R follow) and the adaptation gains, each candidate on
# 40 arms with every link's mass and its inertia within +-20 % (drawn apart: the rotational
# inertia within 0.64-1.44 of the description's), each joint's damping within +-20 % and the
# 1 kg payload at the hand mid-move, the commands one period late, within the joints' effort
# limits.
# The gains of config/panda_500hz.yaml are what this file gives, and only this file:
#   adaptive-ros-tune config/tuning/panda_500hz.yaml --output runs/tune_panda_500hz \
#       --apply config/panda_500hz.yaml
experiment: ../panda_500hz.yaml
campaign:
  trials: 40
  seed: 2
  chunk: 20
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
start:
  adaptive_controller.parameters.poles: 200.0
  adaptive_controller.Y: [1.0]
  adaptive_controller.Z: [1.0]
  adaptive_controller.P1: [0.003]
search:
  adaptive_controller.parameters.poles: [0.5, 1.5]
  adaptive_controller.Y: [0.01, 100.0]
  adaptive_controller.Z: [0.01, 100.0]
  adaptive_controller.P1: [0.1, 10.0]
cost: {percentile: 95, saturated_samples: 0}   # within the description's effort limits
sampler: tpe
candidates: 24
seed: 0
