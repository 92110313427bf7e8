# Example C at 1 kHz, a robot's rate: the flexible-joint robot of flexible_joint.yaml on
# the paper's piecewise move, with a controller that starts from the nominal model (the
# K_g, Phi and theta1 that I, J, K, beta, mgl imply in the paper's own F) and adapts from
# there. Gains from adaptive-ros-tune (config/tuning/flexible_joint_1khz.yaml: every
# physical parameter +-20 %); README, Results.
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
    # companion form of (s + p)^4, p = 119.3 rad/s: the tuner's best (factors 1.49 on the
    # poles, 0.0137 on R, 317 on Y, 1.1e-3 on Z, 1.4e-4 on P1, 2.8e-5 on P2 from a start of
    # p = 80, R = diag(2, .1, .1, .1), Y = Z = 1e-3, P1 = P2 = 1000)
    A_c: [0.0, 1.0, 0.0, 0.0,
          0.0, 0.0, 1.0, 0.0,
          0.0, 0.0, 0.0, 1.0,
          -202324720.21946695, -6785731.990064095, -85344.53660253133, -477.0591482616002]
    R: [0.02749584546209509, 0.0013747922731047546, 0.0013747922731047546,
        0.0013747922731047546]
    B0: [0.0, 0.0, 0.0, 1.0]
    D0: [0.0, 0.0, 0.0, 1.0]      # = B0: the leftover enters where u does
    Y: [0.31734819383683416]
    Z: [1.1178090995205219e-06]
    P1: [0.1367458621619769]
    P2: [0.028234039506316522]
    # The nominal start. With u = G_hat v, G_hat = I J / K, the corrected (36) reads
    # x4' = v - (K beta/IJ) x2 - (K/I + K/J) x3 - (beta/J) x4 - (K mgl/IJ) sin x1
    #       - (beta mgl/IJ) x2 cos x1 - (mgl/I) x3 cos x1 + (mgl/I) x2^2 sin x1
    # (paper-notes section 4), so with a = A_c's last row K_g = [a0, a1 + K beta/IJ,
    # a2 + K/I + K/J, a3 + beta/J, K mgl/IJ, mgl/I, beta mgl/IJ, -mgl/I] gives e4' = a e
    # and Phi w_hat with Phi = -1, theta1 = -[K beta/IJ, K/I + K/J, beta/J, 1]
    # supplies what the reference leaves over.
    K0: [-202324720.21946695, -6773467.847370166, -80491.14516362884, -474.3006155259306,
         301948.7555278665, 740.9822460653842, 2044.02378232139, -740.9822460653842]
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
