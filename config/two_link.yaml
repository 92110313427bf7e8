# Example D: a two-link arm in a vertical plane (models.two_link), both joints moving about
# +-1 rad and back (minimum-jerk legs of 1.5 s), a 0.5 kg payload added at the tip at t = 1 s.
# At 1 kHz, a robot's rate. The controller starts from the nominal model (doc/robot_rates.md):
# K(0) = K_g, Phi(0) = -I, theta1_hat(0) = -a_hat, and adapts from there.
/**:
  ros__parameters:
    sample_period_ns: 1000000     # 1 kHz
    duration: 4.0

/**/plant_simulator:
  ros__parameters:
    plant: two_link
    initial_state: [-1.0, 0.0, 1.0, 0.0]   # [q1, q1', q2, q2']: at the reference's start
    substeps: 4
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
    # A_c = [[0, I], [-Kp I, -Kd I]], Kp = 1e4, Kd = 200: a double pole at -100 rad/s per joint
    A_c: [0.0, 0.0, 1.0, 0.0,
          0.0, 0.0, 0.0, 1.0,
          -10000.0, 0.0, -200.0, 0.0,
          0.0, -10000.0, 0.0, -200.0]
    R: [10000.0, 10000.0, 1.0, 1.0]
    B0: [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]
    D0: [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]
    # Adaptation gains 3000 (P1 = I / 3000): the best of 300, 1000 and 3000 at 1 kHz;
    # at 500 Hz they diverge (doc/robot_rates.md)
    Y: [3000.0]                   # 3000 I (one number: times the identity)
    Z: [3000.0]
    P1: [0.0003333333333333333]
    K0: [-10000.0, 0.0, -200.0, 0.0,
         0.0, -10000.0, 0.0, -200.0]      # K_g: A + B0 K_g = A_c
    Phi0: [-1.0, 0.0, 0.0, -1.0]
    theta1_0: [-1.6666666666666665, -0.5, -0.3333333333333333, -14.715, -4.905, -0.5, -0.5]
    effort_limit: [80.0, 40.0]
