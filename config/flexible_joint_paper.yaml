# Example C with the paper's gains verbatim: R = 0.0002 diag[2, .1, .1, .1], Z = 10 I_4,
# Y = 50 I_8, P1 = 1000 diag[10, 2, 5, 1, 1], eta = [-3, -15, -10, -5], the paper's
# regressor (38). Measured: the link barely moves (doc/paper.md).
/**:
  ros__parameters:
    sample_period_ns: 100000      # 10 kHz
    duration: 1.5

/**/plant_simulator:
  ros__parameters:
    plant: flexible_joint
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
      I: 0.00067478
      J: 0.007362
      K: 3.0
      mgl: 0.5
      regressor: paper            # (38)
    A_c: [0.0, 1.0, 0.0, 0.0,     # (40), eta = [-3, -15, -10, -5]
          0.0, 0.0, 1.0, 0.0,
          0.0, 0.0, 0.0, 1.0,
          -3.0, -15.0, -10.0, -5.0]
    R: [0.0004, 0.00002, 0.00002, 0.00002]
    B0: [0.0, 0.0, 0.0, 1.0]
    D0: [1.0, 0.0, 0.0, 0.0,
         0.0, 1.0, 0.0, 0.0,
         0.0, 0.0, 1.0, 0.0,
         0.0, 0.0, 0.0, 1.0]
    Y: [50.0]
    Z: [10.0]
    P1: [10000.0, 2000.0, 5000.0, 1000.0, 1000.0]
