# A row of the UR5's comparison with measurement noise (doc/baselines.md): PID per joint, with
# its noise-free gains, on 200 plants (seed 7: every link's mass and inertia within +-20 %,
# the 1 kg payload mid-move), every position measured with a 1e-5 rad std and every velocity
# with 1e-2 rad/s (what differencing such positions at 1 kHz gives), the same noise for every
# row:
#   adaptive-ros-compare config/campaigns/compare_ur5_1khz_noise/*.yaml \
#       --output runs/compare_ur5_noise
experiment: ../../ur5_1khz_pid.yaml
trials: 200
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
grid:                             # one point: the same for every plant
  plant_simulator.noise.position_std: [1.0e-5]
  plant_simulator.noise.velocity_std: [1.0e-2]
