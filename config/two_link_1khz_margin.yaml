# Example D on a robot's 1 kHz loop whose commands may land up to four periods late:
# two_link_1khz.yaml with gains searched with the commands three periods late
# (config/tuning/two_link_1khz_margin.yaml: every physical parameter +-20 %). Lower poles
# than two_link_1khz.yaml's, which diverge at three periods: twice its error (a payload at
# the worst moment of the repeated move, 1.3e-3 rad at the elbow), for the margin
# (doc/robot_rates.md).
/**:
  ros__parameters:
    sample_period_ns: 1000000     # 1 kHz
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
    # A_c = [[0, I], [-Kp I, -Kd I]], a double pole at -127.5 rad/s per joint. The search
    # ran with the commands three periods late; offline it tracks with them up to four
    # periods late and diverges at five.
    # The gains (A_c with K0, R, Y, Z, P1, normalisation) are what its tune file gives
    # (the search, its start and its plants are in that file):
    #   adaptive-ros-tune config/tuning/two_link_1khz_margin.yaml --output runs/tune_two_link_1khz_margin \
    #       --apply config/two_link_1khz_margin.yaml
    A_c: [0.0, 0.0, 1.0, 0.0,
          0.0, 0.0, 0.0, 1.0,
          -16259.512180571766, 0.0, -255.02556141641227, 0.0,
          0.0, -16259.512180571766, 0.0, -255.02556141641227]
    R: [593946.6212095266, 593946.6212095266, 59.39466212095265, 59.39466212095265]
    B0: [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]
    D0: [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]
    Y: [3.0653858042447273]       # times the identity
    Z: [91.95849715069578]
    P1: [0.008186062615221411]    # theta1's gain P1^-1 = 122 I
    K0: [-16259.512180571766, 0.0, -255.02556141641227, 0.0,
         0.0, -16259.512180571766, 0.0, -255.02556141641227]      # K_g: A + B0 K_g = A_c
    Phi0: [-1.0, 0.0, 0.0, -1.0]
    theta1_0: [-1.6666666666666665, -0.5, -0.3333333333333333, -14.715, -4.905, -0.5, -0.5]
    effort_limit: [80.0, 40.0]
    # real time: the reference carried to each state's stamp (a robot's reference samples
    # are up to a period old when its state comes)
    reference_timing: extrapolate
    normalisation: 0.0020869003744292585    # each step dt / (1 + mu (|F|^2 + |w_hat|^2 +
                                            # |w_bar|^2))
