# A baseline beside the paper's law on the Panda of panda_1khz.yaml (the same plant, reference,
# rate and command delay): PID per joint as panda_1khz_pid.yaml's, with the nominal model's gravity
# g_hat(q) fed forward.
# Its gains are what config/tuning/panda_1khz_pid_gravity.yaml gives, with the paper's law's budget:
#   adaptive-ros-tune config/tuning/panda_1khz_pid_gravity.yaml --output runs/tune_panda_1khz_pid_gravity \
#       --apply config/panda_1khz_pid_gravity.yaml
# (doc/baselines.md).
/**:
  ros__parameters:
    sample_period_ns: 1000000     # 1 kHz
    duration: 3.0

/**/plant_simulator:
  ros__parameters:
    plant: mujoco
    initial_state: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785,
                    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    substeps: 4
    input_delay: 1                # as on a robot: the command of t_k is applied from t_k+1
    parameters:
      model: example-robot-data/robots/panda_description/urdf/panda.urdf
      locked_joints: [panda_finger_joint1, panda_finger_joint2]    # closed
      payload_body: panda_hand_tcp
    events:
      time: [0.5]                 # mid-move
      parameter: [mass.payload]
      value: [1.0]

/**/reference_generator:
  ros__parameters:
    reference: joint_move
    parameters:
      start: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
      goal: [0.5, -0.285, 0.5, -1.856, 0.5, 2.071, 1.285]
      move_time: 1.0
      hold_time: 0.5

/**/adaptive_controller:
  ros__parameters:
    structure: arm
    parameters:
      description: example-robot-data/robots/panda_description/urdf/panda.urdf
      locked_joints: [panda_finger_joint1, panda_finger_joint2]
    controller: pid
    gains:
      kp: [7583.4607811302285]    # 1/s^2, times each joint's inertia
      kd: [28.802948424291934]
      ki: [9882.034931299266]
      i_clamp: 50.0               # |i_term| before the scaling: w_j i_clamp N m a joint
      inertia_scaled: true
      gravity_feedforward: true
    reference_timing: extrapolate
    anti_windup: true
