# Example C at 1 kHz, a robot's rate: the flexible-joint robot of flexible_joint.yaml on
# the paper's piecewise move, with a controller that starts from the nominal model (the
# K_g, Phi and theta1 that I, J, K, beta, mgl imply in the paper's own F) and adapts from
# there, with integral action on the link's error. Gains from adaptive-ros-tune
# (config/tuning/flexible_joint_1khz.yaml: every physical parameter +-20 %); README, Results.
/**:
  ros__parameters:
    sample_period_ns: 1000000     # 1 kHz
    duration: 1.5

/**/plant_simulator:
  ros__parameters:
    # lock-step: the first sample waits for the controller and the recorder (joint_states)
    # and for the reference generator and the recorder's time source (/clock)
    min_subscribers: 2
    min_clock_subscribers: 2
    plant: flexible_joint         # joints: link (theta1), motor (theta2)
    substeps: 10
    parameters:
      I: 0.00067478
      J: 0.007362
      K: 3.0
      beta: 0.020308318
      mgl: 0.5

/**/reference_generator:
  ros__parameters:
    reference: flexible_joint_trajectory
    min_subscribers: 2            # lock-step: the first tick waits for the controller and recorder
    parameters:
      V_m: 2.38
      T_a: 0.333
      T_b: 0.666
      T_c: 0.999

/**/adaptive_controller:
  ros__parameters:
    structure: flexible_joint
    min_subscribers:              # lock-step: the first answer waits for the simulator and
      effort_command: 2           # the recorder (a late match would lose it from the file)
      effort_controller_commands: 1
      state: 1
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
    # neither the laws nor the frozen start remove (README, Results).
    integral_states: 1
    # companion form of (s + p)^5, p = 149.66 rad/s: the tuner's best (factors 1.497 on the
    # poles, 4.3e-3 on R, 1.6e3 on Y, 5.7e3 on Z, 6.3 on P1, 1.7e-6 on P2 from a start of
    # p = 100, R = diag(275, 0.0275, 0.00137, 0.00137, 0.00137) and the gains of the file
    # without sigma: Y = 0.317, Z = 1.1e-6, P1 = 0.137, P2 = 0.028)
    A_c: [0.0, 1.0, 0.0, 0.0, 0.0,
          0.0, 0.0, 1.0, 0.0, 0.0,
          0.0, 0.0, 0.0, 1.0, 0.0,
          0.0, 0.0, 0.0, 0.0, 1.0,
          -75072634801.4338, -2508160540.691916, -33518841.130450454, -223971.45089014876,
          -748.2837878942535]
    R: [1.190610728762121, 0.00011904308583111162, 5.9521542915555815e-06,
        5.9521542915555815e-06, 5.9521542915555815e-06]
    B0: [0.0, 0.0, 0.0, 0.0, 1.0]
    D0: [0.0, 0.0, 0.0, 0.0, 1.0]   # = B0: the leftover enters where u does
    Y: [518.732106265019]
    Z: [0.006328571653887181]
    P1: [0.8596699274736115]
    P2: [4.861811877733909e-08]
    # The nominal start. With u = G_hat v, G_hat = I J / K, the corrected (36) reads
    # x4' = v - (K beta/IJ) x2 - (K/I + K/J) x3 - (beta/J) x4 - (K mgl/IJ) sin x1
    #       - (beta mgl/IJ) x2 cos x1 - (mgl/I) x3 cos x1 + (mgl/I) x2^2 sin x1
    # (paper-notes section 4), so with a = A_c's last row K_g = [a0, a1, a2 + K beta/IJ,
    # a3 + K/I + K/J, a4 + beta/J, K mgl/IJ, mgl/I, beta mgl/IJ, -mgl/I] (on F = [sigma,
    # e, sin x1, x3 cos x1, x2 cos x1, x2^2 sin x1]) gives e4' = a [sigma, e] and Phi w_hat
    # with Phi = -1, theta1 = -[K beta/IJ, K/I + K/J, beta/J, 1] supplies what the
    # reference leaves over.
    K0: [-75072634801.4338, -2508160540.691916, -33506576.987756528, -219118.05945124628,
         -745.5252551585838, 301948.7555278665, 740.9822460653842, 2044.02378232139,
         -740.9822460653842]
    Phi0: [-1.0]
    theta1_0: [-12264.14269392834, -4853.391438902493, -2.758532735669655, -1.0]

# What a run records (ros2 run adaptive_ros mcap_recorder --ros-args --params-file FILE
# -p output:=run.mcap): joint_states only once the other topics are matched, so the
# simulator, which waits for it, starts the loop with the recording ready.
/**/mcap_recorder:
  ros__parameters:
    use_sim_time: true
    topics: [joint_states, reference, effort_command, effort_controller/commands,
             adaptive_controller/state]
    ready_topics: [reference, effort_command, effort_controller/commands,
                   adaptive_controller/state]
    gate_topics: [joint_states]
