# Example C: flexible-joint robot (31)-(42) tracking the piecewise trajectory (41)-(42),
# tuned gains: A_c with all four poles at -80 rad/s, the linear disturbance regressor (the
# row [r_d', r_d'', r_d''', r_d''''] in the last row of w_bar, the term the derivation leaves
# over, doc/paper.md), G_hat = I J / K (nominal). Y, Z, P1, P2 from a grid search
# at 10 kHz (doc/examples.md: 1.09e-3 rad with |u| <= 0.78 N m; gains of ten times less give 3.63e-3, 2.05).
/**:
  ros__parameters:
    sample_period_ns: 100000      # 10 kHz
    duration: 1.5

/**/plant_simulator:
  ros__parameters:
    plant: flexible_joint         # joints: link (theta1), motor (theta2)
    substeps: 2
    parameters:
      I: 0.00067478
      J: 0.007362
      K: 3.0
      beta: 0.020308318
      mgl: 0.5

/**/reference_generator:
  ros__parameters:
    reference: flexible_joint_trajectory
    parameters:
      V_m: 2.38
      T_a: 0.333
      T_b: 0.666
      T_c: 0.999

/**/adaptive_controller:
  ros__parameters:
    structure: flexible_joint
    parameters:
      I: 0.00067478               # nominal values: the map to [th1, th1', th1'', th1''']
      J: 0.007362                 # and G_hat = I J / K
      K: 3.0
      mgl: 0.5
      regressor: linear
    # companion form of (s + 80)^4
    A_c: [0.0, 1.0, 0.0, 0.0,
          0.0, 0.0, 1.0, 0.0,
          0.0, 0.0, 0.0, 1.0,
          -40960000.0, -2048000.0, -38400.0, -320.0]
    R: [2.0, 0.1, 0.1, 0.1]
    B0: [0.0, 0.0, 0.0, 1.0]
    D0: [1.0, 0.0, 0.0, 0.0,      # I_4 (J(e) = I_4 in the paper)
         0.0, 1.0, 0.0, 0.0,
         0.0, 0.0, 1.0, 0.0,
         0.0, 0.0, 0.0, 1.0]
    Y: [100000.0]                 # 10^5 I_8
    Z: [30.0]                     # 30 I_4
    P1: [0.001]                   # 10^-3 I_4: adaptation gain P1^-1 = 1000
    P2: [0.3]                     # 0.3 I_4
