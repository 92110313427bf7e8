# Example B: one-link robot on a tilted surface (26)-(30), the paper's gains,
# with the mass change m: 1 -> 0.8 at t = 0.5 s. Misprints of (29) corrected as in
# doc/paper.md; the tilt phi is not given in the paper: pi/6 here.
/**:
  ros__parameters:
    sample_period_ns: 100000      # 10 kHz: these gains diverge at 1 kHz
    duration: 2.0

/**/plant_simulator:
  ros__parameters:
    plant: one_link
    initial_state: [0.0, 0.0]     # e(0) = 0 with q_r(0) = 0
    substeps: 2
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
    # A_c as printed: Hurwitz, so it yields P, though no K_g reaches it (doc/paper.md).
    A_c: [-2.0, 1.0, 0.5, -3.0]
    R: [100.0, 500.0]
    B0: [0.0, 1.0]
    D0: [0.0, 1.0]
    Y: [6000.0]
    Z: [8000.0]
    P1: [10.0, 0.1, 0.02, 0.05, 0.02]
