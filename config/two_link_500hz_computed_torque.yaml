# A baseline beside the paper's law on the two-link arm of two_link_500hz.yaml (the same
# plant, payload, reference, rate and command delay): computed torque on the nominal model,
# the paper's law frozen at its nominal start (u = M_hat(q)(q_r'' - Kp e - Kd e') + C_hat q'
# + g_hat + F_hat q'), only its poles to choose.
# Its gains are what config/tuning/two_link_500hz_computed_torque.yaml gives, with the paper's
# law's budget:
#   adaptive-ros-tune config/tuning/two_link_500hz_computed_torque.yaml \
#       --output runs/tune_two_link_500hz_computed_torque \
#       --apply config/two_link_500hz_computed_torque.yaml
# (doc/baselines.md).
/**:
  ros__parameters:
    sample_period_ns: 2000000     # 500 Hz
    duration: 4.0

/**/plant_simulator:
  ros__parameters:
    plant: two_link
    initial_state: [-1.0, 0.0, 1.0, 0.0]   # [q1, q1', q2, q2']: at the reference's start
    substeps: 4
    input_delay: 1                # the command of t_k is applied from t_k+1
    parameters:                   # links of 1 m and 1 kg, centres of mass at mid-length
      m1: 1.0
      l1: 1.0
      lc1: 0.5
      I1: 0.08333333333333333     # m l^2 / 12
      m2: 1.0
      l2: 1.0
      lc2: 0.5
      I2: 0.08333333333333333
      payload: 0.0
      fv1: 0.5
      fv2: 0.5
      g: 9.81
    events:
      time: [1.0]
      parameter: [payload]
      value: [0.5]

/**/reference_generator:
  ros__parameters:
    reference: point_to_point
    parameters:
      start_1: -1.0
      goal_1: 1.0
      start_2: 1.0
      goal_2: -1.0
      move_time: 1.5
      hold_time: 0.5
      cycles: 1

/**/adaptive_controller:
  ros__parameters:
    structure: two_link           # x = [e; e'], F = x, w_bar = M_hat^-1 Y, gain M_hat(q)
    start_frozen: true            # K = K_g, Phi = -I, theta1_hat = theta1_0 held
    # A_c = [[0, I], [-Kp I, -Kd I]] and K0 = K_g: what the tune file gives
    A_c: [0.0, 0.0, 1.0, 0.0,
          0.0, 0.0, 0.0, 1.0,
          -25613.490619647662, 0.0, -320.08427636228333, 0.0,
          0.0, -25613.490619647662, 0.0, -320.08427636228333]
    R: [387980.0, 387980.0, 38.798, 38.798]
    B0: [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]
    D0: [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]
    Y: [4.2154]                   # times the identity
    Z: [71.918]
    P1: [0.00027166]              # theta1's gain P1^-1 = 3681 I
    K0: [-25613.490619647662, 0.0, -320.08427636228333, 0.0,
         0.0, -25613.490619647662, 0.0, -320.08427636228333]  # K_g: A + B0 K_g = A_c
    Phi0: [-1.0, 0.0, 0.0, -1.0]
    theta1_0: [-1.6666666666666665, -0.5, -0.3333333333333333, -14.715, -4.905, -0.5, -0.5]
    effort_limit: [80.0, 40.0]
    # real time: the reference carried to each state's stamp (a robot's reference samples
    # are up to a period old when its state comes)
    reference_timing: extrapolate
    normalisation: 0.0047534      # each step dt / (1 + mu (|F|^2 + |w_hat|^2 + |w_bar|^2))
