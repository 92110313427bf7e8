# Example D on a robot's 1 kHz loop whose commands may land up to four periods late:
# two_link_1khz.yaml with gains searched with the commands three periods late
# (config/tuning/two_link_1khz_margin.yaml: every physical parameter +-20 %). Lower poles
# than two_link_1khz.yaml's, which diverge at three periods: twice its error (a payload at
# the worst moment of the repeated move, 1.3e-3 rad at the elbow), for the margin. README,
# Results.
/**:
  ros__parameters:
    sample_period_ns: 1000000     # 1 kHz
    duration: 4.0

/**/plant_simulator:
  ros__parameters:
    min_subscribers: 2
    min_clock_subscribers: 2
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
    min_subscribers: 2            # lock-step: the first tick waits for the controller and recorder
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
    min_subscribers:              # lock-step: the first answer waits for the simulator and
      effort_command: 2           # the recorder (a late match would lose it from the file)
      effort_controller_commands: 1
      state: 1
    # A_c = [[0, I], [-Kp I, -Kd I]], a double pole at -127.5 rad/s per joint, and the
    # gains below: the best of four searches (the last two config/tuning/
    # two_link_1khz_margin.yaml), the first
    # from two_link.yaml's gains with forward Euler (p95 1.16e-3 rad on its set, 1.8e-3 and
    # 2.5e-3 rad on the wall-clock robot), the second from its best with the normalised laws
    # and the commands two periods late (poles at -185.5: p95 5.4e-4 on its set, but it
    # diverges with three: two_link_1khz.yaml), the third and fourth from the second with the
    # commands three periods late
    # (40 candidates, then 80 from the third's best, seed 1: factors 0.694 x 0.990 on the
    # poles, 0.0458 x 33.4 on R, 15.6 x 0.0466 on Y, 0.0396 x 32.3 on Z, 0.786 x 38.3 on P1,
    # 0.0514 x 8.54 on mu): p95 6.9e-4 on its set three periods late; offline it tracks with
    # the commands up to four periods late and diverges at five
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

/**/mcap_recorder:
  ros__parameters:
    use_sim_time: true
    topics: [joint_states, reference, effort_command, effort_controller/commands,
             adaptive_controller/state]
    ready_topics: [reference, effort_command, effort_controller/commands,
                   adaptive_controller/state]
    gate_topics: [joint_states]
