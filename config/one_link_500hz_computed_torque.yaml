# A baseline beside the paper's law on the one-link robot of one_link_500hz.yaml (the same
# plant, mass change, reference, rate and command delay): computed torque on the nominal
# model, the paper's law frozen at its nominal start (u = m l^2 (q_r'' - Kp e - Kd e') + d q'
# + m g l cos(q + phi) with the nominal values), only its poles to choose. Its gains are what
# config/tuning/one_link_500hz_computed_torque.yaml gives, with the paper's law's budget:
#   adaptive-ros-tune config/tuning/one_link_500hz_computed_torque.yaml \
#       --output runs/tune_one_link_500hz_computed_torque \
#       --apply config/one_link_500hz_computed_torque.yaml
# (doc/baselines.md).
/**:
  ros__parameters:
    sample_period_ns: 2000000     # 500 Hz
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
    structure: one_link           # F = e, w_bar = [q_r, q_r', cos q, sin q, r]
    # A_c = [[0, 1], [-p^2, -2 p]], a double pole at -p (p = 110.6 rad/s).
    # A_c and K0 (K_g): what the tune file gives
    A_c: [0.0, 1.0, -14626.493393854524, -241.88009805094555]
    R: [10493.708726799056, 52476.45577074378]
    B0: [0.0, 1.0]
    D0: [0.0, 1.0]
    Y: [3836.836316162893]
    Z: [72.82679123292355]
    P1: [134274.59490213904, 1342.7459490213903, 268.5149513661058, 671.4500109965828,
         268.5149513661058]
    # The nominal start: with m l^2 = 1, e'' = u - d e' + w_bar theta1, so K_g = [-p^2,
    # -2 p + d], Phi = -1 and theta1 = [16, 8 - d, -(g/l) cos phi, (g/l) sin phi, -1]
    # (doc/paper.md) make A + B0 K_g = A_c and cancel w exactly.
    normalisation: 0.5330369748126059  # each step dt / (1 + mu (|F|^2 + |w_hat|^2 + |w_bar|^2))
    K0: [-14626.493393854524, -240.88009805094555]
    Phi0: [-1.0]
    theta1_0: [16.0, 7.0, -8.487048957087499, 4.9, -1.0]
    # real time: the reference carried to each state's stamp (a robot's reference samples
    # are up to a period old when its state comes)
    reference_timing: extrapolate
    effort_limit: [30.0]          # above what the campaigns needed (18.6 N m at most)
    anti_windup: true             # the laws hold while the effort is clipped (a restart)
    start_frozen: true            # K = K_g, Phi = -1, theta1_hat = theta1_0 held
