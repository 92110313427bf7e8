# A UR5 (6 joints) from its robot description, on a robot's 1 kHz loop: the arm structure
# builds the controller's nominal model from the URDF with Pinocchio, the plant is MuJoCo's
# model of the same file (its geometry dropped), with a 1 kg payload at the tool added
# mid-move and each command applied one period after its state. The URDF is the
# example-robot-data wheel's. Every joint moves 0.5 rad out and back at once. doc/arms.md.
/**:
  ros__parameters:
    sample_period_ns: 1000000     # 1 kHz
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
      poles: 316.56060066116703   # A_c: a double pole at -poles rad/s a joint; K0 to match
    # A_c, B0, D0, R (each joint weighed by its inertia), the nominal start (K0 = K_g,
    # Phi0 = -I, theta1_0 = -the description's inertial parameters and damping) and the
    # effort limits come from the description (doc/arms.md)
    Y: [38.19726536237287]
    Z: [93.8209293518728]
    P1: [0.0007654909562971021]
    reference_timing: extrapolate
    anti_windup: true
