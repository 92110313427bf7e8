# Example C with the paper's gains verbatim: R = 0.0002 diag[2, .1, .1, .1], Z = 10 I_4,
# Y = 50 I_8, P1 = 1000 diag[10, 2, 5, 1, 1], eta = [-3, -15, -10, -5], the paper's
# regressor (38). Measured: the link barely moves (README, paper-notes section 4).
/**:
  ros__parameters:
    sample_period_ns: 100000      # 10 kHz
    duration: 1.5

/**/plant_simulator:
  ros__parameters:
    # lock-step: the first sample waits for the controller and the recorder (joint_states)
    # and for the reference generator and the recorder's time source (/clock)
    min_subscribers: 2
    min_clock_subscribers: 2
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
