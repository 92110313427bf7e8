# A baseline beside the paper's law on the two-link arm of two_link_500hz.yaml (the same
# plant, payload, reference, rate and command delay): PID per joint as in
# two_link_500hz_pid.yaml with the nominal model's gravity fed forward. Its gains are what
# config/tuning/two_link_500hz_pid_gravity.yaml gives, with the paper's law's budget:
#   adaptive-ros-tune config/tuning/two_link_500hz_pid_gravity.yaml \
#       --output runs/tune_two_link_500hz_pid_gravity \
#       --apply config/two_link_500hz_pid_gravity.yaml
# (doc/baselines.md).
/**:
  ros__parameters:
    sample_period_ns: 2000000     # 500 Hz
    duration: 4.0

/**/plant_simulator:
  ros__parameters:
    plant: two_link
    initial_state: [-1.0, 0.0, 1.0, 0.0]   # [q1, q1', q2, q2']: at the reference's start
    substeps: 4
    input_delay: 1                # the command of t_k is applied from t_k+1
    parameters:                   # links of 1 m and 1 kg, centres of mass at mid-length
      m1: 1.0
      l1: 1.0
      lc1: 0.5
      I1: 0.08333333333333333     # m l^2 / 12
      m2: 1.0
      l2: 1.0
      lc2: 0.5
      I2: 0.08333333333333333
      payload: 0.0
      fv1: 0.5
      fv2: 0.5
      g: 9.81
    events:
      time: [1.0]
      parameter: [payload]
      value: [0.5]

/**/reference_generator:
  ros__parameters:
    reference: point_to_point
    parameters:
      start_1: -1.0
      goal_1: 1.0
      start_2: 1.0
      goal_2: -1.0
      move_time: 1.5
      hold_time: 0.5
      cycles: 1

/**/adaptive_controller:
  ros__parameters:
    structure: arm                # the arm of models.two_link, from its description
    parameters:
      description: config/models/two_link.urdf
    controller: pid
    gains:
      kp: [8668.797878014657]     # 1/s^2, times each joint's inertia
      kd: [65.65886949390307]
      ki: [64449.91035789688]
      i_clamp: 20.0               # |i_term| before the scaling: w_j i_clamp N m a joint
      inertia_scaled: true
      gravity_feedforward: true
    reference_timing: extrapolate
    anti_windup: true
