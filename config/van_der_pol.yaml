# Example A: chaotic forced van der Pol oscillator (22)-(25), the paper's gains.
# Plant sign corrected (paper-notes section 2): v'' - mu (1 - v^2) v' + v = u + q cos(omega t).
/**:
  ros__parameters:
    sample_period_ns: 1000000     # 1 kHz
    duration: 60.0

/**/plant_simulator:
  ros__parameters:
    # lock-step: the first sample waits for the controller and the recorder (joint_states)
    # and for the reference generator and the recorder's time source (/clock)
    min_subscribers: 2
    min_clock_subscribers: 2
    plant: van_der_pol
    initial_state: [1.0, 1.0]     # x(0) = [v, v']
    substeps: 4
    parameters:
      mu: 5.0
      q: 5.0                      # unknown to the controller
      omega: 2.463

/**/reference_generator:
  ros__parameters:
    reference: none               # regulation to the origin
    min_subscribers: 2            # lock-step: the first tick waits for the controller and recorder

/**/adaptive_controller:
  ros__parameters:
    structure: van_der_pol        # F = [x2, x1^2 x2], w_bar = cos(omega t) I_2
    min_subscribers:              # lock-step: the first answer waits for the simulator and
      effort_command: 2           # the recorder (a late match would lose it from the file)
      effort_controller_commands: 1
      state: 1
    parameters:
      omega: 2.463
      disturbance_dim: 2          # theta1 = [0, q], D0 = I_2, as in the paper
    A_c: [0.0, 1.0, -1.0, -0.8]   # (24), beta = 0.8
    R: [0.005, 12.5]              # diag
    B0: [0.0, 1.0]
    D0: [1.0, 0.0, 0.0, 1.0]
    Y: [1.0]                      # 1 I_2
    Z: [0.5]                      # 0.5 I_2
    P1: [100.0, 25.0]             # diag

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
