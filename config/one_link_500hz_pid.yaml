# A baseline beside the paper's law on the one-link robot of one_link_500hz.yaml (the same
# plant, mass change, reference, rate and command delay):
# PID per joint (control_toolbox's form), its gains scaled by the link's inertia
# (m l^2 = 1 kg m^2 nominal), no model beyond that.
# Its gains are what config/tuning/one_link_500hz_pid.yaml gives, with the paper's
# law's budget:
#   adaptive-ros-tune config/tuning/one_link_500hz_pid.yaml \
#       --output runs/tune_one_link_500hz_pid \
#       --apply config/one_link_500hz_pid.yaml
# (doc/baselines.md).
/**:
  ros__parameters:
    sample_period_ns: 2000000     # 500 Hz
    duration: 2.0

/**/plant_simulator:
  ros__parameters:
    plant: one_link
    initial_state: [0.0, 0.0]
    substeps: 4
    input_delay: 1                # as on a robot: the command of t_k is applied from t_k+1
    parameters:
      m: 1.0
      l: 1.0
      d: 1.0
      g: 9.8
      phi: 0.5235987755982988     # pi/6
    events:
      time: [0.5]
      parameter: [m]
      value: [0.8]

/**/reference_generator:
  ros__parameters:
    reference: reference_model    # (27): q_r'' = -16 q_r - 8 q_r' + r, r = sin(20 t)
    parameters:
      a0: 16.0
      a1: 8.0
      r_amplitude: 1.0
      r_omega: 20.0

/**/adaptive_controller:
  ros__parameters:
    structure: one_link_arm       # the robot's nominal model: m = l = d = 1, g = 9.8, phi = pi/6
    controller: pid
    gains:
      kp: [24371.299109726413]    # 1/s^2, times the link's inertia
      kd: [311.977510872733]
      ki: [705726.6544020725]
      i_clamp: 30.0               # |i_term| before the scaling (1 kg m^2): the effort limit
      inertia_scaled: true
    reference_timing: extrapolate
    effort_limit: [30.0]          # the law's
    anti_windup: true
