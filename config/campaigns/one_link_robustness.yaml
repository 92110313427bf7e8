# Monte-Carlo robustness of example B (one_link.yaml, the paper's gains at 10 kHz) over its
# first second: the link's mass, friction and tilt off their nominal values, a scale on the
# adaptation gain Y, and measurement noise. adaptive-ros-campaign
# config/campaigns/one_link_robustness.yaml --output runs/campaign
experiment: ../one_link.yaml
trials: 1000
seed: 1
chunk: 100
duration: 1.0
worst: 3
draw:
  plant_simulator.parameters.m: {uniform: [0.7, 1.3]}
  plant_simulator.parameters.d: {uniform: [0.5, 1.5]}
  plant_simulator.parameters.phi: {normal: [0.5235987755982988, 0.1]}
  adaptive_controller.Y: {scale: {log_uniform: [0.3, 3.0]}}
  plant_simulator.noise.position_std: {log_uniform: [1.0e-7, 1.0e-5]}
