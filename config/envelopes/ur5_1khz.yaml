# The envelope of a real arm for the UR5 at 1 kHz (config/ur5_1khz.yaml), as campaign draws
# (doc/certification.md, "The envelope of a real arm"). Where each range comes from:
# - every link's mass and inertia within +-20 % (the description's values are CAD estimates);
# - a payload from 0 to 5 kg (UR5 rated payload) at the tool, attached at a time drawn
#   over the first 2.5 s of the 3 s move (the file's 1 kg event at 0.5 s, its mass and
#   time scaled);
# - armature (the reflected inertia of each joint's geared rotor) 0-0.1 kg m^2 a joint: the
#   description has none; MuJoCo Menagerie's UR5e and Panda models set 0.1 on every joint
#   (their README: "not carefully tuned"). The controller's model has none;
# - Coulomb friction: no identification at hand for the UR5: 0-2 N m, the friction loss the other
#   arms of the example-robot-data wheel state in their descriptions (1-2 N m a joint).
#   The controller's model has none;
# - each command 1 or 2 periods late; positions measured with noise of 1e-6 to 1e-5 rad std
#   (a 20-bit encoder's quantum is 6e-6 rad), velocities 1e-3 to 1e-2 rad/s (differencing such
#   positions at 1 kHz).
# Certify the shipped gains on 1 000 fresh plants of it:
#   adaptive-ros-certify config/envelopes/ur5_1khz.yaml --seed 1 --output runs/cert_ur5_1khz
experiment: ../ur5_1khz.yaml
trials: 1000
seed: 1
chunk: 50
worst: 3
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
