# A baseline beside the paper's law on the one-link robot of one_link_1khz.yaml (the same
# plant, mass change, reference, rate and command delay):
# Slotine-Li adaptive control on the robot's nominal model (pi = [m l^2, d,
# m l cos phi, m l sin phi] from its start), following the reference model's q_r''.
# Its gains are what config/tuning/one_link_1khz_slotine_li.yaml gives, with the paper's
# law's budget:
#   adaptive-ros-tune config/tuning/one_link_1khz_slotine_li.yaml \
#       --output runs/tune_one_link_1khz_slotine_li \
#       --apply config/one_link_1khz_slotine_li.yaml
# (doc/baselines.md).
/**:
  ros__parameters:
    sample_period_ns: 1000000     # 1 kHz
    duration: 2.0

/**/plant_simulator:
  ros__parameters:
    plant: one_link
    initial_state: [0.0, 0.0]
    substeps: 4
    input_delay: 1                # as on a robot: the command of t_k is applied from t_k+1
    parameters:
      m: 1.0
      l: 1.0
      d: 1.0
      g: 9.8
      phi: 0.5235987755982988     # pi/6
    events:
      time: [0.5]
      parameter: [m]
      value: [0.8]

/**/reference_generator:
  ros__parameters:
    reference: reference_model    # (27): q_r'' = -16 q_r - 8 q_r' + r, r = sin(20 t)
    parameters:
      a0: 16.0
      a1: 8.0
      r_amplitude: 1.0
      r_omega: 20.0

/**/adaptive_controller:
  ros__parameters:
    structure: one_link_arm       # the robot's nominal model: m = l = d = 1, g = 9.8, phi = pi/6
    controller: slotine_li
    gains:
      lambda_: 93.40427399154288  # 1/s: s = e' + lambda_ e
      kd: 108.90016415522075      # 1/s: K_D = kd m l^2
      gamma: 19.031810996236256   # Gamma = gamma I
    reference_timing: extrapolate
    effort_limit: [30.0]          # the law's
    anti_windup: true
