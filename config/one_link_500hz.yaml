# Example B at 500 Hz: one_link_1khz.yaml sampled at 2 ms, each command a period (2 ms)
# late, with the normalised adaptation (forward Euler of (6)-(9) fails on a quarter of the
# +-20 % plants at this rate). The gains, mu included, from adaptive-ros-tune
# (config/tuning/one_link_500hz.yaml) starting from the 1 kHz ones; README, Results.
/**:
  ros__parameters:
    sample_period_ns: 2000000     # 500 Hz
    duration: 2.0

/**/plant_simulator:
  ros__parameters:
    min_subscribers: 2
    min_clock_subscribers: 2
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
    min_subscribers: 2            # lock-step: the first tick waits for the controller and recorder
    parameters:
      a0: 16.0
      a1: 8.0
      r_amplitude: 1.0
      r_omega: 20.0

/**/adaptive_controller:
  ros__parameters:
    structure: one_link           # F = e, w_bar = [q_r, q_r', cos q, sin q, r]
    min_subscribers:              # lock-step: the first answer waits for the simulator and
      effort_command: 2           # the recorder (a late match would lose it from the file)
      effort_controller_commands: 1
      state: 1
    # A_c = [[0, 1], [-p^2, -2 p]], a double pole at -p: p = 104.3 rad/s and the gains
    # below are the tuner's best (factors 0.869 on the poles, 45.6 on R, 3.00 on Y, 0.213
    # on Z, 0.429 on P1, 2.17 on mu from one_link_1khz.yaml's gains and mu = 0.1).
    A_c: [0.0, 1.0, -10882.64, -208.6398]
    R: [331.57, 1658.1]
    B0: [0.0, 1.0]
    D0: [0.0, 1.0]
    Y: [6385.3]
    Z: [1050.4]
    P1: [7843.5, 78.435, 15.685, 39.222, 15.685]
    # The nominal start: with m l^2 = 1, e'' = u - d e' + w_bar theta1, so K_g = [-p^2,
    # -2 p + d], Phi = -1 and theta1 = [16, 8 - d, -(g/l) cos phi, (g/l) sin phi, -1]
    # (paper-notes section 3) make A + B0 K_g = A_c and cancel w exactly.
    normalisation: 0.2165         # each step dt / (1 + mu (|F|^2 + |w_hat|^2 + |w_bar|^2))
    K0: [-10882.64, -207.6398]
    Phi0: [-1.0]
    theta1_0: [16.0, 7.0, -8.487048957087499, 4.9, -1.0]
    # real time: the reference carried to each state's stamp (a robot's reference samples
    # are up to a period old when its state comes)
    reference_timing: extrapolate
    effort_limit: [30.0]          # above what the campaigns needed (18.6 N m at most)
    anti_windup: true             # the laws hold while the effort is clipped (a restart)

/**/mcap_recorder:
  ros__parameters:
    use_sim_time: true
    topics: [joint_states, reference, effort_command, effort_controller/commands,
             adaptive_controller/state]
    ready_topics: [reference, effort_command, effort_controller/commands,
                   adaptive_controller/state]
    gate_topics: [joint_states]
