# A row of the one-link robot's comparison at 500 Hz (doc/baselines.md): PID with gravity
# feed-forward, on the same 1000 plants (seed 7: every physical parameter within +-20 %, the
# mass change at 0.5 s), the commands one period late:
#   adaptive-ros-compare config/campaigns/compare_one_link_500hz/*.yaml \
#       --output runs/compare_one_link_500hz
experiment: ../../one_link_500hz_pid_gravity.yaml
trials: 1000
seed: 7
chunk: 500
worst: 1
draw:
  plant_simulator.parameters.m: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.l: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.d: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.g: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.phi: {scale: {uniform: [0.8, 1.2]}}
