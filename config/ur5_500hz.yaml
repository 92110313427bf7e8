# The UR5 of ur5_1khz.yaml on a 500 Hz loop: the same arm, plant, payload and move,
# sampled at 2 ms, each command a period (2 ms) late. The gains are what
# config/tuning/ur5_500hz.yaml gives (the 1 kHz file's search from the same start):
#   adaptive-ros-tune config/tuning/ur5_500hz.yaml --output runs/tune_ur5_500hz \
#       --apply config/ur5_500hz.yaml
# doc/baselines.md.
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
      poles: 159.5940843168998    # A_c: a double pole at -poles rad/s a joint; K0 to match
    # A_c, B0, D0, R (each joint weighed by its inertia), the nominal start (K0 = K_g,
    # Phi0 = -I, theta1_0 = -the description's inertial parameters and damping) and the
    # effort limits come from the description (doc/arms.md)
    Y: [0.043639035845289754]
    Z: [0.06877432857119414]
    P1: [0.0071480686156576625]
    reference_timing: extrapolate
    anti_windup: true
