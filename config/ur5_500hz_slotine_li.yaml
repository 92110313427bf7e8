# A baseline beside the paper's law on the UR5 of ur5_500hz.yaml (the same plant, reference, rate
# and command delay): Slotine-Li's adaptive law on the same regressor and nominal start as the
# paper's law.
# Its gains are what config/tuning/ur5_500hz_slotine_li.yaml gives, with the paper's law's budget:
#   adaptive-ros-tune config/tuning/ur5_500hz_slotine_li.yaml --output runs/tune_ur5_500hz_slotine_li \
#       --apply config/ur5_500hz_slotine_li.yaml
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
    controller: slotine_li
    gains:
      lambda_: 221.24912139252723  # 1/s: s = e' + lambda_ e
      kd: 29.648454413463355      # 1/s: K_D = kd W
      gamma: 0.35398403955302166   # Gamma = gamma I
    reference_timing: extrapolate
    anti_windup: true
