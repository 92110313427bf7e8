# The UR5 at 1 kHz (ur5_1khz.yaml) tuned for a real arm's envelope instead of the nominal arm:
# the poles (A_c, K0 and R follow) and the adaptation gains, from the shipped gains, each
# candidate on 150 plants of config/envelopes/ur5_1khz.yaml (its draws, with the tuning seed
# 2), the cost the CVaR 95 % of the plants' max errors, a candidate with any plant lost or
# saturated refused; the winner then run on 1 000 fresh plants (seed 1):
#   adaptive-ros-tune config/tuning/ur5_1khz_envelope.yaml --output runs/tune_ur5_envelope
# Not applied: its winner is not certified (0 lost, 12 saturated of the 1 000; 12 minutes
# here), so the tuner leaves it in best.yaml (doc/certification.md).
experiment: ../ur5_1khz.yaml
campaign:
  trials: 150
  seed: 2
  chunk: 75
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
    plant_simulator.parameters.armature.shoulder_pan_joint: {uniform: [0.0, 0.1]}
    plant_simulator.parameters.armature.shoulder_lift_joint: {uniform: [0.0, 0.1]}
    plant_simulator.parameters.armature.elbow_joint: {uniform: [0.0, 0.1]}
    plant_simulator.parameters.armature.wrist_1_joint: {uniform: [0.0, 0.1]}
    plant_simulator.parameters.armature.wrist_2_joint: {uniform: [0.0, 0.1]}
    plant_simulator.parameters.armature.wrist_3_joint: {uniform: [0.0, 0.1]}
    plant_simulator.parameters.frictionloss.shoulder_pan_joint: {uniform: [0.0, 2.0]}
    plant_simulator.parameters.frictionloss.shoulder_lift_joint: {uniform: [0.0, 2.0]}
    plant_simulator.parameters.frictionloss.elbow_joint: {uniform: [0.0, 2.0]}
    plant_simulator.parameters.frictionloss.wrist_1_joint: {uniform: [0.0, 2.0]}
    plant_simulator.parameters.frictionloss.wrist_2_joint: {uniform: [0.0, 2.0]}
    plant_simulator.parameters.frictionloss.wrist_3_joint: {uniform: [0.0, 2.0]}
    plant_simulator.events.value: {scale: {uniform: [0.0, 5.0]}}     # kg: the file's 1 kg scaled
    plant_simulator.events.time: {scale: {uniform: [0.0, 5.0]}}      # s: the file's 0.5 s scaled
    plant_simulator.input_delay: {uniform: [0.5, 2.5]}                 # rounded: 1 or 2 periods
    plant_simulator.noise.position_std: {log_uniform: [1.0e-6, 1.0e-5]}
    plant_simulator.noise.velocity_std: {log_uniform: [1.0e-3, 1.0e-2]}
start:                          # the nominal arm's gains (ur5_1khz.yaml)
  adaptive_controller.parameters.poles: 316.56060066116703
  adaptive_controller.Y: [38.19726536237287]
  adaptive_controller.Z: [93.8209293518728]
  adaptive_controller.P1: [0.0007654909562971021]
search:
  adaptive_controller.parameters.poles: [0.4, 1.2]
  adaptive_controller.Y: [0.01, 10.0]
  adaptive_controller.Z: [0.01, 10.0]
  adaptive_controller.P1: [0.1, 10.0]
cost: {objective: cvar95, refuse: [lost, saturated]}
sampler: tpe
candidates: 16
seed: 0
certify: {trials: 1000, seed: 1}
