# Gains for the computed torque baseline on the Panda (panda_500hz_computed_torque.yaml), with the
# budget of the paper's law's (tuning/panda_500hz.yaml): the same 40 arms (seed 2), cost, sampler,
# seed and number of candidates; only what is searched is the controller's own.
# The gains of config/panda_500hz_computed_torque.yaml are what this file gives:
#   adaptive-ros-tune config/tuning/panda_500hz_computed_torque.yaml \
#       --output runs/tune_panda_500hz_computed_torque \
#       --apply config/panda_500hz_computed_torque.yaml
experiment: ../panda_500hz_computed_torque.yaml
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
search:
  adaptive_controller.parameters.poles: [0.5, 2.0]
cost: {percentile: 95, saturated_samples: 0}   # within the description's effort limits
sampler: tpe
candidates: 24
seed: 0
