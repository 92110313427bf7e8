# The Panda of panda_1khz.yaml on a 500 Hz loop: the same arm, plant, payload and move,
# sampled at 2 ms, each command a period (2 ms) late. The gains are what
# config/tuning/panda_500hz.yaml gives (the 1 kHz file's search from the same start):
#   adaptive-ros-tune config/tuning/panda_500hz.yaml --output runs/tune_panda_500hz \
#       --apply config/panda_500hz.yaml
# doc/baselines.md.
/**:
  ros__parameters:
    sample_period_ns: 2000000     # 500 Hz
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
      poles: 177.41279015096046   # A_c: a double pole at -poles rad/s a joint; K0 to match
    # A_c, B0, D0, R (each joint weighed by its inertia), the nominal start (K0 = K_g,
    # Phi0 = -I, theta1_0 = -the description's inertial parameters and damping) and the
    # effort limits come from the description (doc/arms.md)
    Y: [0.4556671913921477]
    Z: [0.11434638743472199]
    P1: [0.010606903887446437]
    reference_timing: extrapolate
    anti_windup: true
