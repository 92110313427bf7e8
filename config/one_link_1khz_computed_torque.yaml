# A baseline beside the paper's law on the one-link robot of one_link_1khz.yaml (the same
# plant, mass change, reference, rate and command delay): computed torque on the nominal
# model, the paper's law frozen at its nominal start (u = m l^2 (q_r'' - Kp e - Kd e') + d q'
# + m g l cos(q + phi) with the nominal values), only its poles to choose. Its gains are what
# config/tuning/one_link_1khz_computed_torque.yaml gives, with the paper's law's budget:
#   adaptive-ros-tune config/tuning/one_link_1khz_computed_torque.yaml \
#       --output runs/tune_one_link_1khz_computed_torque \
#       --apply config/one_link_1khz_computed_torque.yaml
# (doc/baselines.md).
/**:
  ros__parameters:
    sample_period_ns: 1000000     # 1 kHz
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
    structure: one_link           # F = e, w_bar = [q_r, q_r', cos q, sin q, r]
    # A_c = [[0, 1], [-p^2, -2 p]], a double pole at -p (p = 100.09 rad/s): reachable,
    # unlike the printed one (doc/paper.md). The search ran with the commands three
    # periods late, a margin of two over the one a robot loop gives (a loaded machine's
    # commands land 2-3 ms late; gains searched with a margin of one lost the arm there).
    # A_c and K0 (K_g): what the tune file gives
    A_c: [0.0, 1.0, -11227.219656855039, -211.91715020736748]
    R: [1.0427097094773545, 5.2142659752865095]
    B0: [0.0, 1.0]
    D0: [0.0, 1.0]
    Y: [26252.90106317566]
    Z: [5667.214051634101]
    P1: [1067631.891216033, 10676.318912160328, 2135.030062666038, 5338.743755495235,
         2135.030062666038]
    # The nominal start: with m l^2 = 1, e'' = u - d e' + w_bar theta1, so K_g = [-p^2,
    # -2 p + d], Phi = -1 and theta1 = [16, 8 - d, -(g/l) cos phi, (g/l) sin phi, -1]
    # (doc/paper.md) make A + B0 K_g = A_c and cancel w exactly.
    K0: [-11227.219656855039, -210.91715020736748]
    Phi0: [-1.0]
    theta1_0: [16.0, 7.0, -8.487048957087499, 4.9, -1.0]
    # real time: the reference carried to each state's stamp (a robot's reference samples
    # are up to a period old when its state comes)
    reference_timing: extrapolate
    effort_limit: [30.0]          # above what the campaigns needed (18.6 N m at most)
    anti_windup: true             # the laws hold while the effort is clipped (a restart)
    start_frozen: true            # K = K_g, Phi = -1, theta1_hat = theta1_0 held
