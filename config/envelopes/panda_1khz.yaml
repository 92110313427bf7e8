# The envelope of a real arm for the Franka Panda at 1 kHz (config/panda_1khz.yaml), as campaign draws
# (doc/certification.md, "The envelope of a real arm"). Where each range comes from:
# - every link's mass and inertia within +-20 % (the description's values are CAD estimates);
# - a payload from 0 to 3 kg (Panda rated payload) at the tool, attached at a time drawn
#   over the first 2.5 s of the 3 s move (the file's 1 kg event at 0.5 s, its mass and
#   time scaled);
# - armature (the reflected inertia of each joint's geared rotor) 0-0.1 kg m^2 a joint: the
#   description has none; MuJoCo Menagerie's UR5e and Panda models set 0.1 on every joint
#   (their README: "not carefully tuned"). The controller's model has none;
# - Coulomb friction: 0-0.7 N m: Gaz et al. (IEEE RA-L 2019) identify a sigmoid friction of
#   amplitude 0.30-1.28 N m on the Panda's joints, about +-0.15-0.64 N m around zero speed.
#   The controller's model has none;
# - each command 1 or 2 periods late; positions measured with noise of 1e-6 to 1e-5 rad std
#   (a 20-bit encoder's quantum is 6e-6 rad), velocities 1e-3 to 1e-2 rad/s (differencing such
#   positions at 1 kHz).
# Certify the shipped gains on 1 000 fresh plants of it:
#   adaptive-ros-certify config/envelopes/panda_1khz.yaml --seed 1 --output runs/cert_panda_1khz
experiment: ../panda_1khz.yaml
trials: 1000
seed: 1
chunk: 50
worst: 3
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
  plant_simulator.parameters.armature.panda_joint1: {uniform: [0.0, 0.1]}
  plant_simulator.parameters.armature.panda_joint2: {uniform: [0.0, 0.1]}
  plant_simulator.parameters.armature.panda_joint3: {uniform: [0.0, 0.1]}
  plant_simulator.parameters.armature.panda_joint4: {uniform: [0.0, 0.1]}
  plant_simulator.parameters.armature.panda_joint5: {uniform: [0.0, 0.1]}
  plant_simulator.parameters.armature.panda_joint6: {uniform: [0.0, 0.1]}
  plant_simulator.parameters.armature.panda_joint7: {uniform: [0.0, 0.1]}
  plant_simulator.parameters.frictionloss.panda_joint1: {uniform: [0.0, 0.7]}
  plant_simulator.parameters.frictionloss.panda_joint2: {uniform: [0.0, 0.7]}
  plant_simulator.parameters.frictionloss.panda_joint3: {uniform: [0.0, 0.7]}
  plant_simulator.parameters.frictionloss.panda_joint4: {uniform: [0.0, 0.7]}
  plant_simulator.parameters.frictionloss.panda_joint5: {uniform: [0.0, 0.7]}
  plant_simulator.parameters.frictionloss.panda_joint6: {uniform: [0.0, 0.7]}
  plant_simulator.parameters.frictionloss.panda_joint7: {uniform: [0.0, 0.7]}
  plant_simulator.events.value: {scale: {uniform: [0.0, 3.0]}}     # kg: the file's 1 kg scaled
  plant_simulator.events.time: {scale: {uniform: [0.0, 5.0]}}      # s: the file's 0.5 s scaled
  plant_simulator.input_delay: {uniform: [0.5, 2.5]}                 # rounded: 1 or 2 periods
  plant_simulator.noise.position_std: {log_uniform: [1.0e-6, 1.0e-5]}
  plant_simulator.noise.velocity_std: {log_uniform: [1.0e-3, 1.0e-2]}
