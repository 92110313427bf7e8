# Example D at 500 Hz: two_link_1khz.yaml sampled at 2 ms, each command a period (2 ms)
# late, with the normalised adaptation (forward Euler of (6)-(9) diverges at this rate).
# The gains, mu included, from adaptive-ros-tune (config/tuning/two_link_500hz.yaml);
# doc/robot_rates.md.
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
    # A_c = [[0, I], [-Kp I, -Kd I]], a double pole at -144.7 rad/s per joint.
    # The gains (A_c with K0, R, Y, Z, P1, normalisation) are what its tune file gives
    # (the search, its start and its plants are in that file):
    #   adaptive-ros-tune config/tuning/two_link_500hz.yaml --output runs/tune_two_link_500hz \
    #       --apply config/two_link_500hz.yaml
    A_c: [0.0, 0.0, 1.0, 0.0,
          0.0, 0.0, 0.0, 1.0,
          -20938.51, 0.0, -289.4029, 0.0,
          0.0, -20938.51, 0.0, -289.4029]
    R: [444.12, 444.12, 0.044412, 0.044412]
    B0: [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]
    D0: [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]
    Y: [0.52558]                  # times the identity
    Z: [248.96]
    P1: [2.5092e-06]              # theta1's gain P1^-1 = 3.99e5 I
    K0: [-20938.51, 0.0, -289.4029, 0.0,
         0.0, -20938.51, 0.0, -289.4029]      # K_g: A + B0 K_g = A_c
    Phi0: [-1.0, 0.0, 0.0, -1.0]
    theta1_0: [-1.6666666666666665, -0.5, -0.3333333333333333, -14.715, -4.905, -0.5, -0.5]
    effort_limit: [80.0, 40.0]
    # real time: the reference carried to each state's stamp (a robot's reference samples
    # are up to a period old when its state comes)
    reference_timing: extrapolate
    normalisation: 0.00042358     # each step dt / (1 + mu (|F|^2 + |w_hat|^2 + |w_bar|^2))
