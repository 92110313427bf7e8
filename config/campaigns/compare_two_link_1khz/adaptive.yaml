# A row of the two-link arm's comparison (doc/baselines.md): the paper's law (Theorem 2.1),
# adapting, on the same 1000 arms (seed 7: every physical parameter within +-20 %, the 0.5 kg
# payload at 1 s), the commands one period late:
#   adaptive-ros-compare config/campaigns/compare_two_link_1khz/*.yaml \
#       --output runs/compare_two_link_1khz
experiment: ../../two_link_1khz.yaml
trials: 1000
seed: 7
chunk: 250
worst: 1
draw:
  plant_simulator.parameters.m1: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.l1: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.lc1: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.I1: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.m2: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.l2: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.lc2: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.I2: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.fv1: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.fv2: {scale: {uniform: [0.8, 1.2]}}
  plant_simulator.parameters.g: {scale: {uniform: [0.8, 1.2]}}
