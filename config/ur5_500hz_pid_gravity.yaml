# A baseline beside the paper's law on the UR5 of ur5_500hz.yaml (the same plant, reference, rate
# and command delay): PID per joint as ur5_500hz_pid.yaml's, with the nominal model's gravity
# g_hat(q) fed forward.
# Its gains are what config/tuning/ur5_500hz_pid_gravity.yaml gives, with the paper's law's budget:
#   adaptive-ros-tune config/tuning/ur5_500hz_pid_gravity.yaml --output runs/tune_ur5_500hz_pid_gravity \
#       --apply config/ur5_500hz_pid_gravity.yaml
# (doc/baselines.md).
/**:
  ros__parameters:
    sample_period_ns: 2000000     # 500 Hz
    duration: 3.0

/**/plant_simulator:
  ros__parameters:
    plant: mujoco
    initial_state: [0.0, -1.2, 1.2, -1.5, -1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    substeps: 4
    input_delay: 1                # as on a robot: the command of t_k is applied from t_k+1
    parameters:
      model: example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
      payload_body: tool0         # a point mass at the tool flange, 0 kg until the event
    events:
      time: [0.5]                 # mid-move
      parameter: [mass.payload]
      value: [1.0]

/**/reference_generator:
  ros__parameters:
    reference: joint_move
    parameters:
      start: [0.0, -1.2, 1.2, -1.5, -1.5, 0.0]
      goal: [0.5, -0.7, 1.7, -1.0, -1.0, 0.5]
      move_time: 1.0
      hold_time: 0.5

/**/adaptive_controller:
  ros__parameters:
    structure: arm
    parameters:
      description: example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
    controller: pid
    gains:
      kp: [4580.171660087133]     # 1/s^2, times each joint's inertia
      kd: [106.82469378806137]
      ki: [28305.54113044924]
      i_clamp: 50.0               # |i_term| before the scaling: w_j i_clamp N m a joint
      inertia_scaled: true
      gravity_feedforward: true
    reference_timing: extrapolate
    anti_windup: true
