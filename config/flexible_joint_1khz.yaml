# Example C at 1 kHz, a robot's rate: the flexible-joint robot of flexible_joint.yaml on
# the paper's piecewise move, with a controller that starts from the nominal model (the
# K_g, Phi and theta1 that I, J, K, beta, mgl imply in the paper's own F) and adapts from
# there, with integral action on the link's error. Gains from adaptive-ros-tune
# (config/tuning/flexible_joint_1khz.yaml: every physical parameter +-20 %); doc/robot_rates.md.
/**:
  ros__parameters:
    sample_period_ns: 1000000     # 1 kHz
    duration: 1.5

/**/plant_simulator:
  ros__parameters:
    plant: flexible_joint         # joints: link (theta1), motor (theta2)
    substeps: 10
    input_delay: 1                # as on a robot: the command of t_k is applied from t_k+1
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
      regressor: linear_matched    # w_bar the row [r_d', r_d'', r_d''', r_d''''], D0 = B0
    # Integral action: x = [sigma, e1, e2, e3, e4] with sigma' = e1 (the link's error). The
    # state map's x3 = (K (th2 - th1) - mgl sin th1) / I uses the nominal K, mgl and I; on a
    # plant 20 % off it is wrong by some 150 rad/s^2 at the top of the move, and without
    # sigma the loop settles where a2 e3 balances a0 e1: a link error of 0.05-0.15 rad that
    # neither the laws nor the frozen start remove (doc/robot_rates.md).
    integral_states: 1
    # A_c: the companion form of (s + p)^5 (p = 133.7 rad/s).
    # The gains (A_c with K0, R, Y, Z, P1, P2) are what its tune file gives
    # (the search, its start and its plants are in that file):
    #   adaptive-ros-tune config/tuning/flexible_joint_1khz.yaml --output runs/tune_flexible_joint_1khz \
    #       --apply config/flexible_joint_1khz.yaml
    A_c: [0.0, 1.0, 0.0, 0.0, 0.0,
          0.0, 0.0, 1.0, 0.0, 0.0,
          0.0, 0.0, 0.0, 1.0, 0.0,
          0.0, 0.0, 0.0, 0.0, 1.0,
          -42750892303.64683, -1598549729.6912487, -23909313.706446134, -178804.34724531998,
          -668.5887137196531]
    R: [0.006675585724558726, 6.674577216415811e-07, 3.337288608207906e-08,
        3.337288608207906e-08, 3.337288608207906e-08]
    B0: [0.0, 0.0, 0.0, 0.0, 1.0]
    D0: [0.0, 0.0, 0.0, 0.0, 1.0]   # = B0: the leftover enters where u does
    Y: [1852.670766158698]
    Z: [0.045111161316400986]
    P1: [99.44611149732725]
    P2: [1.4512847303954528e-11]
    # The nominal start. With u = G_hat v, G_hat = I J / K, the corrected (36) reads
    # x4' = v - (K beta/IJ) x2 - (K/I + K/J) x3 - (beta/J) x4 - (K mgl/IJ) sin x1
    #       - (beta mgl/IJ) x2 cos x1 - (mgl/I) x3 cos x1 + (mgl/I) x2^2 sin x1
    # (doc/paper.md), so with a = A_c's last row K_g = [a0, a1, a2 + K beta/IJ,
    # a3 + K/I + K/J, a4 + beta/J, K mgl/IJ, mgl/I, beta mgl/IJ, -mgl/I] (on F = [sigma,
    # e, sin x1, x3 cos x1, x2 cos x1, x2^2 sin x1]) gives e4' = a [sigma, e] and Phi w_hat
    # with Phi = -1, theta1 = -[K beta/IJ, K/I + K/J, beta/J, 1] supplies what the
    # reference leaves over.
    K0: [-42750892303.64683, -1598549729.6912487, -23897049.563752208, -173950.9558064175,
         -665.8301809839835, 301948.7555278665, 740.9822460653842, 2044.02378232139,
         -740.9822460653842]
    Phi0: [-1.0]
    theta1_0: [-12264.14269392834, -4853.391438902493, -2.758532735669655, -1.0]
