# A baseline beside the paper's law on the UR5 of ur5_500hz.yaml (the same plant, reference, rate
# and command delay): computed torque on the nominal model: the paper's law frozen at its nominal
# start (u = M_hat(q)(q_r'' - Kp e - Kd e') + C_hat q' + g_hat), only its poles to choose.
# Its gains are what config/tuning/ur5_500hz_computed_torque.yaml gives, the same budget as the
# paper's law's (doc/baselines.md).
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
      poles: 158.84988209439058   # A_c: a double pole at -poles rad/s a joint; K0 to match
    start_frozen: true            # K = K_g, Phi = -I, theta1_hat = -pi_hat held
    Y: [1.0]                      # the laws' gains: unused, the laws held
    Z: [1.0]
    P1: [1.0]
    reference_timing: extrapolate
    anti_windup: true
